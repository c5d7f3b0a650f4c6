#include "geograd/nn/linear.h"

#include <cmath>

#include "geograd/nn/init.h"
#include "geograd/ops/elementwise.h"
#include "geograd/ops/linalg.h"
#include "geograd/ops/reduce.h"

namespace geograd::nn {

Linear::Linear(int64_t in, int64_t out, bool with_bias) : in_features(in), out_features(out) {
  GEOGRAD_CHECK(in >= 0 && out >= 0, "Linear: negative size (in ", in, ", out ", out, ")");
  weight = register_parameter("weight", Tensor::empty(Shape{out, in}));
  if (with_bias) bias = register_parameter("bias", Tensor::empty(Shape{out}));
  reset_parameters();
}

void Linear::reset_parameters() {
  if (in_features == 0) {  // torch leaves an empty weight alone and zeroes the bias
    if (bias.defined()) init::zeros(bias);
    return;
  }
  init::kaiming_uniform(weight, std::sqrt(5.0));
  if (bias.defined()) {
    const double bound = 1.0 / std::sqrt(static_cast<double>(in_features));
    init::uniform(bias, -bound, bound);
  }
}

Tensor Linear::forward(const Tensor& x) {
  GEOGRAD_CHECK_SHAPE(x.dim() >= 1 && x.size(-1) == in_features, "Linear(", in_features, ", ", out_features,
                      "): input of shape ", x.shape().str(), " does not end in ", in_features);
  return linear(x, weight, bias);
}

WeightNormLinear::WeightNormLinear(int64_t in, int64_t out, bool with_bias) : in_features(in), out_features(out) {
  GEOGRAD_CHECK(in > 0 && out > 0, "WeightNormLinear: size in ", in, ", out ", out, " (both must be positive)");
  const Linear plain(in, out, with_bias);  // torch wraps an initialised nn.Linear
  if (with_bias) bias = register_parameter("bias", plain.bias.clone());
  weight_g = register_parameter("weight_g", sqrt(sum(plain.weight * plain.weight, {1}, true)).detach());
  weight_v = register_parameter("weight_v", plain.weight.clone());
}

Tensor WeightNormLinear::weight() const {
  return weight_v * (weight_g / sqrt(sum(weight_v * weight_v, {1}, true)));
}

Tensor WeightNormLinear::forward(const Tensor& x) {
  GEOGRAD_CHECK_SHAPE(x.dim() >= 1 && x.size(-1) == in_features, "WeightNormLinear(", in_features, ", ", out_features,
                      "): input of shape ", x.shape().str(), " does not end in ", in_features);
  return linear(x, weight(), bias);
}

}  // namespace geograd::nn
