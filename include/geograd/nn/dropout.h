#pragma once
// Dropout layer, x: any shape -> same shape. Active in training mode only (see
// ops/dropout.h for the mask); in eval it returns x itself.
#include "geograd/nn/module.h"
#include "geograd/ops/dropout.h"

namespace geograd::nn {

class Dropout : public Layer {
 public:
  explicit Dropout(double p = 0.5) : p(p) {
    GEOGRAD_CHECK(p >= 0 && p < 1, "Dropout: probability must be in [0, 1), got ", p);
  }
  Tensor forward(const Tensor& x) override { return dropout(x, p, is_training()); }
  double p;
};

}  // namespace geograd::nn
