#include "geograd/nn/norm.h"

#include "geograd/ops/normalize.h"

namespace geograd::nn {

namespace {
void check_channels(const Tensor& x, int64_t channels, const char* layer) {
  GEOGRAD_CHECK_SHAPE(x.defined() && x.dim() >= 1 && x.size(-1) == channels, layer, "(", channels,
                      "): input of shape ", x.defined() ? x.shape().str() : "undefined", " does not have ", channels,
                      " channels in its last dim");
}
}  // namespace

void NormLayer::register_affine(int64_t channels) {
  weight = register_parameter("weight", Tensor::ones(Shape{channels}));
  bias = register_parameter("bias", Tensor::zeros(Shape{channels}));
}

BatchNorm::BatchNorm(int64_t c, const BatchNormOptions& o) : num_features(c), options(o) {
  GEOGRAD_CHECK(c > 0, "BatchNorm: num_features must be positive, got ", c);
  GEOGRAD_CHECK(!o.momentum || (*o.momentum >= 0 && *o.momentum <= 1), "BatchNorm: momentum must be in [0, 1], got ",
                o.momentum.value_or(0));
  if (o.affine) register_affine(c);
  if (o.track_running_stats) {
    running_mean = register_buffer("running_mean", Tensor::zeros(Shape{c}));
    running_var = register_buffer("running_var", Tensor::ones(Shape{c}));
    num_batches_tracked = register_buffer("num_batches_tracked", Tensor::zeros(Shape{}, DType::I64));
  }
}

Tensor BatchNorm::forward(const Tensor& x, const NormFusion& fused) {
  check_channels(x, num_features, "BatchNorm");
  const bool track = options.track_running_stats;
  double momentum = 0;
  if (is_training() && track) {
    const int64_t seen = ++num_batches_tracked.data<int64_t>()[0];
    momentum = options.momentum ? *options.momentum : 1.0 / static_cast<double>(seen);
  }
  // Batch statistics while training, and always when no running ones are kept.
  return batch_norm(x, track ? running_mean : Tensor(), track ? running_var : Tensor(), weight, bias,
                    is_training() || !track, momentum, options.eps, fused);
}

GroupNorm::GroupNorm(int64_t groups, int64_t channels, double eps, bool affine)
    : num_groups(groups), num_channels(channels), eps(eps) {
  GEOGRAD_CHECK(groups > 0 && channels > 0 && channels % groups == 0, "GroupNorm: ", channels,
                " channels do not split into ", groups, " groups");
  if (affine) register_affine(channels);
}

Tensor GroupNorm::forward(const Tensor& x, const NormFusion& fused) {
  check_channels(x, num_channels, "GroupNorm");
  return group_norm(x, num_groups, weight, bias, eps, fused);
}

InstanceNorm::InstanceNorm(int64_t c, double eps, bool affine) : num_features(c), eps(eps) {
  GEOGRAD_CHECK(c > 0, "InstanceNorm: num_features must be positive, got ", c);
  if (affine) register_affine(c);
}

Tensor InstanceNorm::forward(const Tensor& x, const NormFusion& fused) {
  check_channels(x, num_features, "InstanceNorm");
  return instance_norm(x, weight, bias, eps, fused);
}

LayerNorm::LayerNorm(int64_t d, double eps, bool affine) : normalized_size(d), eps(eps) {
  GEOGRAD_CHECK(d > 0, "LayerNorm: normalized size must be positive, got ", d);
  if (affine) register_affine(d);
}

Tensor LayerNorm::forward(const Tensor& x, const NormFusion& fused) {
  check_channels(x, normalized_size, "LayerNorm");
  return layer_norm(x, weight, bias, eps, fused);
}

}  // namespace geograd::nn
