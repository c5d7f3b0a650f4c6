#pragma once
// Normalisation layers, all expressed through one fused op, Standardize, plus a
// broadcast affine (x * weight + bias over the last dim, channels-last):
//
//   Standardize views a contiguous x as (P, A, C, B) and, for each (p, c),
//   normalises the A*B elements x[p, :, c, :] to x_hat = (x - mean) / sqrt(var + eps)
//   (biased variance). The four layers are choices of the view:
//     batch_norm    x (..., C)     P = 1, A = numel / C, C,      B = 1
//     instance_norm x (B, N, C)    P = B, A = N,         C,      B = 1
//     group_norm    x (B, N, C)    P = B, A = N,         groups, B = C / groups
//     layer_norm    x (..., D)     P = 1, A = 1,         rows,   B = D
//   The kernel walks x in memory order (rows of C*B contiguous elements, one
//   accumulator per statistic), so the channels-last layouts need no permuted
//   copy even though a statistic's elements are strided. Sums are in double.
#include <vector>

#include "geograd/ops/record.h"

namespace geograd {
namespace ops {

struct NormView {
  int64_t P = 1, A = 1, C = 1, B = 1;
};

// x: (P, A, C, B) as NormView (any shape of that numel) -> x_hat, same shape.
// Backward (per statistic, n = A * B): dx = invstd * (g - mean(g) - x_hat * mean(g * x_hat)).
struct Standardize {
  static constexpr const char* name = "standardize";
  NormView v;
  double eps = 1e-5;
  Tensor batch_mean, batch_var;  // optional outputs (P * C): set by the caller, filled by forward
  Tensor xhat, invstd;           // saved
  Tensor forward(const Tensor& x);
  std::vector<Tensor> backward(const Tensor& g, Needs n);
};

}  // namespace ops

// The fused op itself (x_hat, no affine).
inline Tensor standardize(const Tensor& x, const ops::NormView& v, double eps) {
  ops::Standardize op;
  op.v = v, op.eps = eps;
  return record(op, x);
}

// x: (N, C) or (B, N, C), statistics per channel (last dim) over all other dims.
// Training (or no running stats given): batch statistics, and running_mean /
// running_var (C), when defined, are updated in place as torch does:
// r = (1 - momentum) * r + momentum * s, with the unbiased batch variance.
// Eval: the running statistics. weight / bias (C) may be undefined.
Tensor batch_norm(const Tensor& x, Tensor running_mean, Tensor running_var, const Tensor& weight,
                  const Tensor& bias, bool training, double momentum = 0.1, double eps = 1e-5);
// x: (B, N, C), statistics per (sample, group of C / groups channels) over N and
// the group's channels; weight / bias (C) may be undefined.
Tensor group_norm(const Tensor& x, int64_t groups, const Tensor& weight, const Tensor& bias, double eps = 1e-5);
// x: (B, N, C), statistics per (sample, channel) over N; weight / bias (C) may be
// undefined (torch's InstanceNorm default is affine = False).
Tensor instance_norm(const Tensor& x, const Tensor& weight = Tensor(), const Tensor& bias = Tensor(),
                     double eps = 1e-5);
// x: (..., D), statistics per row over the last dim; weight / bias (D) may be undefined.
Tensor layer_norm(const Tensor& x, const Tensor& weight, const Tensor& bias, double eps = 1e-5);

}  // namespace geograd
