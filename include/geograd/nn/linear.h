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

}  // namespace geograd::nn
