#pragma once
// MLP: x (..., widths.front()) -> (..., widths.back()).
// A Sequential of Linear layers with, between them, an optional norm, an
// activation and an optional dropout, in torchvision.ops.MLP's order:
//   Linear, [norm], activation, [Dropout], ..., Linear
// widths = {in, hidden..., out}; children are numbered as in the equivalent
// torch nn.Sequential (a Dropout of p = 0 is left out, so Linear, ReLU, Linear
// names its weights "0.weight" and "2.weight").
#include <functional>
#include <memory>
#include <vector>

#include "geograd/nn/activation.h"
#include "geograd/nn/container.h"

namespace geograd::nn {

struct MLPOptions {
  ActivationSpec activation{};
  // Builds the norm layer for a given width (e.g. BatchNorm); empty = none.
  std::function<std::shared_ptr<Layer>(int64_t width)> norm;
  double dropout = 0.0;
  bool bias = true;
  // Also put norm, activation and dropout after the last Linear (the shared
  // point-wise MLPs of PointNet and DGCNN end that way).
  bool activate_last = false;
};

class MLP : public Sequential {
 public:
  explicit MLP(const std::vector<int64_t>& widths, const MLPOptions& options = {});
};

}  // namespace geograd::nn
