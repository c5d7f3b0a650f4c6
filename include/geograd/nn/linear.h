#pragma once
// Linear: y = x W^T + b on the last dim. x: (..., in) -> (..., out); weight
// (out, in), bias (out). On channels-last features (rows are points or edges)
// this is also the 1x1 convolution.
// Default init as torch.nn.Linear: weight by kaiming_uniform(a = sqrt(5)), i.e.
// U(-1/sqrt(in), 1/sqrt(in)), and bias U(-1/sqrt(in), 1/sqrt(in)).
#include "geograd/nn/module.h"

namespace geograd::nn {

class Linear : public Layer {
 public:
  Linear(int64_t in_features, int64_t out_features, bool bias = true);
  Tensor forward(const Tensor& x) override;
  void reset_parameters();

  int64_t in_features, out_features;
  Tensor weight, bias;  // bias undefined when built without one
};

// WeightNormLinear: torch.nn.utils.weight_norm(nn.Linear(in, out)) with its
// default dim 0 (Salimans and Kingma 2016). The weight is re-parameterised per
// output row as
//   weight = weight_g * weight_v / ||weight_v||     (norm over each row of v)
// and rebuilt from the two trained parameters at every forward (a composite of
// registered ops), so the gradient reaches both the direction v and the length g.
// Parameters carry torch's names and shapes: bias (out), weight_g (out, 1),
// weight_v (out, in). Initialisation as torch: v is nn.Linear's initial weight and
// g its row norms, so the layer starts as the plain Linear would.
class WeightNormLinear : public Layer {
 public:
  WeightNormLinear(int64_t in_features, int64_t out_features, bool bias = true);
  Tensor forward(const Tensor& x) override;
  // The effective (out, in) weight, differentiable in weight_g and weight_v.
  Tensor weight() const;

  int64_t in_features, out_features;
  Tensor bias, weight_g, weight_v;  // bias undefined when built without one
};

}  // namespace geograd::nn
