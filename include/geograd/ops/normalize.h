#pragma once
// Normalisation layers, all expressed through one fused op, FusedNorm:
//
//   y = act(x_hat * weight + bias + residual),   x_hat = (x' - mean) / sqrt(var + eps)
//
// with x' = x or relu(x) (a ReLU before the norm, as in MeshCNN's residual
// blocks). x is viewed as (P, A, C, B) and each (p, c) normalises its A*B elements
// x[p, :, c, :] (biased variance). Element i of x takes weight[i % K] and
// bias[i % K], K dividing the row of C*B (the last dim for the layers below).
// weight, bias, residual (x's shape) and both ReLUs are each optional. The four
// layers are choices of the view, each taking its NormFusion inside the op:
//     batch_norm    x (..., C)     P = 1, A = numel / C, C,      B = 1
//     instance_norm x (B, N, C)    P = B, A = N,         C,      B = 1
//     group_norm    x (B, N, C)    P = B, A = N,         groups, B = C / groups
//     layer_norm    x (..., D)     P = 1, A = 1,         rows,   B = D
// Unfused, ReLU -> norm -> affine -> add -> ReLU makes about a dozen passes over
// memory and keeps five tensors for backward; FusedNorm reads x twice forward
// (statistics, output) and its inputs twice backward, and keeps x_hat (and y and
// x, which the neighbouring layers hold anyway).
// The kernel walks x in memory order in blocks of whole rows, with one double
// accumulator per element of a row (vectorised), and sums the blocks in a fixed
// order, so the result does not depend on the thread count.
#include <vector>

#include "geograd/ops/record.h"
#include "geograd/tensor/shape.h"

namespace geograd {

// What the fused op does around the normalisation:
// y = relu?(norm(relu_input ? relu(x) : x) + residual).
struct NormFusion {
  Tensor residual;  // x's shape, or undefined
  bool relu = false;
  bool relu_input = false;
};

namespace ops {

struct NormView {
  int64_t P = 1, A = 1, C = 1, B = 1;
};

// x: (P, A, C, B) as NormView (any shape of that numel); weight, bias: K values
// (K divides C*B) or undefined; residual: x's shape or undefined -> y, x's shape.
// Backward (per statistic, n = A * B, gh = relu'(y) * g * weight):
//   dx = invstd * (gh - mean(gh) - x_hat * mean(gh * x_hat)),
// or dx = invstd * gh with given (constant) statistics.
struct FusedNorm {
  static constexpr const char* name = "fused_norm";
  NormView v;
  double eps = 1e-5;
  bool relu = false, relu_input = false;  // see NormFusion
  bool keep = true;              // save for backward (false under no-grad)
  Tensor batch_mean, batch_var;  // optional outputs (P * C): set by the caller, filled by forward
  Tensor given_mean, given_var;  // optional (P * C): normalise with these constants instead (eval)
  // saved
  Tensor xhat, invstd, weight, y, input;  // input: x, for the input ReLU's mask
  int64_t affine_size = 1;  // values in weight / bias
  Shape bias_shape;
  bool has_bias = false, has_residual = false;
  Tensor forward(const Tensor& x, const Tensor& w, const Tensor& b, const Tensor& residual);
  std::vector<Tensor> backward(const Tensor& g, Needs n);
};

}  // namespace ops

// The fused op without affine or epilogue: x_hat.
Tensor standardize(const Tensor& x, const ops::NormView& v, double eps);
// The statistics of fused_norm, P * C values each: receive the batch's (given =
// false; either may be undefined), or are the constants to use (given = true,
// both defined: batch norm in eval).
struct NormStats {
  Tensor mean, var;
  bool given = false;
};

// The whole fused op (see above).
Tensor fused_norm(const Tensor& x, const ops::NormView& v, const Tensor& weight, const Tensor& bias, double eps,
                  const NormFusion& fused = {}, const NormStats& stats = {});

// x: (N, C) or (B, N, C), statistics per channel (last dim) over all other dims.
// Training (or no running stats given): batch statistics, and running_mean /
// running_var (C), when defined, are updated in place as torch does:
// r = (1 - momentum) * r + momentum * s, with the unbiased batch variance.
// Eval: the running statistics. weight / bias (C) may be undefined.
Tensor batch_norm(const Tensor& x, Tensor running_mean, Tensor running_var, const Tensor& weight,
                  const Tensor& bias, bool training, double momentum = 0.1, double eps = 1e-5,
                  const NormFusion& fused = {});
// x: (B, N, C), statistics per (sample, group of C / groups channels) over N and
// the group's channels; weight / bias (C) may be undefined.
Tensor group_norm(const Tensor& x, int64_t groups, const Tensor& weight, const Tensor& bias, double eps = 1e-5,
                  const NormFusion& fused = {});
// x: (B, N, C), statistics per (sample, channel) over N; weight / bias (C) may be
// undefined (torch's InstanceNorm default is affine = False).
Tensor instance_norm(const Tensor& x, const Tensor& weight = Tensor(), const Tensor& bias = Tensor(),
                     double eps = 1e-5, const NormFusion& fused = {});
// x: (..., D), statistics per row over the last dim; weight / bias (D) may be undefined.
Tensor layer_norm(const Tensor& x, const Tensor& weight, const Tensor& bias, double eps = 1e-5,
                  const NormFusion& fused = {});

}  // namespace geograd
