#pragma once
// Normalisation layers on channels-last features (channels are the last dim), with
// torch's parameter and buffer names so checkpoints map onto PyTorch's:
//   BatchNorm     x (N, C) or (B, N, C): torch's BatchNorm1d/2d (the same thing
//                 channels-last). weight, bias (C); buffers running_mean,
//                 running_var (C) and num_batches_tracked (int64 scalar).
//   GroupNorm     x (B, N, C): weight, bias (C).
//   InstanceNorm  x (B, N, C): per (sample, channel) over N; affine off by
//                 default as in torch (running statistics are not supported).
//   LayerNorm     x (..., D) over the last dim: weight, bias (D).
// Each can end with a residual add and a ReLU inside its fused op:
// forward(x, {residual, relu}) = relu?(norm(x) + residual).
#include <optional>

#include "geograd/nn/module.h"
#include "geograd/ops/normalize.h"

namespace geograd::nn {

class NormLayer : public Layer {
 public:
  Tensor forward(const Tensor& x) override { return forward(x, NormFusion{}); }
  virtual Tensor forward(const Tensor& x, const NormFusion& fused) = 0;

  Tensor weight, bias;  // (C) affine parameters, undefined without affine

 protected:
  // weight = 1, bias = 0 over `channels`, as torch initialises them.
  void register_affine(int64_t channels);
};

struct BatchNormOptions {
  double eps = 1e-5;
  // Weight of the new batch in the running statistics; nullopt = cumulative
  // average over all batches seen (torch's momentum=None).
  std::optional<double> momentum = 0.1;
  bool affine = true;
  bool track_running_stats = true;  // false: batch statistics in eval too
};

class BatchNorm : public NormLayer {
 public:
  using NormLayer::forward;
  explicit BatchNorm(int64_t num_features, const BatchNormOptions& options = {});
  Tensor forward(const Tensor& x, const NormFusion& fused) override;

  int64_t num_features;
  BatchNormOptions options;
  Tensor running_mean, running_var, num_batches_tracked;  // undefined without tracking
};

class GroupNorm : public NormLayer {
 public:
  using NormLayer::forward;
  GroupNorm(int64_t num_groups, int64_t num_channels, double eps = 1e-5, bool affine = true);
  Tensor forward(const Tensor& x, const NormFusion& fused) override;

  int64_t num_groups, num_channels;
  double eps;
};

class InstanceNorm : public NormLayer {
 public:
  using NormLayer::forward;
  explicit InstanceNorm(int64_t num_features, double eps = 1e-5, bool affine = false);
  Tensor forward(const Tensor& x, const NormFusion& fused) override;

  int64_t num_features;
  double eps;
};

class LayerNorm : public NormLayer {
 public:
  using NormLayer::forward;
  explicit LayerNorm(int64_t normalized_size, double eps = 1e-5, bool elementwise_affine = true);
  Tensor forward(const Tensor& x, const NormFusion& fused) override;

  int64_t normalized_size;
  double eps;
};

}  // namespace geograd::nn
