#pragma once
// linear_norm_act: the per-point layer of PointNet / PointNet++ / DGCNN heads,
//   y = act(BatchNorm(x W^T + b))       (W undefined: y = act(BatchNorm(x + b)))
// as one op. Unfused, Linear then FusedNorm keep three (rows, O)
// tensors per layer for backward (z, x_hat, y) and pass over z four times;
// this op keeps one (the pre-norm z; the output mask is recomputed from it) and
// computes the statistics in one pass next to the GEMM.
//
// Training: batch statistics (biased variance), running stats (when given)
// updated in place as torch does (unbiased variance). The Linear bias cancels
// under batch statistics, so it is added to the batch mean instead of every row.
// Eval: running statistics folded into one per-channel scale and shift.
// Sums are in double over fixed blocks of rows, combined in block order, so the
// result does not depend on the thread count.
//
// max_over_points: y = max over dim -2 of the above, (..., N, C) -> (..., O), the
// end of every PointNet-style point MLP. The activated (rows, O) tensor and its
// dense gradient are never formed: the activations are monotone and the norm is
// per-channel affine, so the max is taken on z (its min where gamma < 0), and
// backward sends the gradient to that one row per group and channel (the first
// one on ties), plus the dense part through the batch statistics.
#include "geograd/ops/record.h"

namespace geograd {

enum class FusedActivation { Identity, Relu, LeakyRelu };

struct LinearNormOptions {
  bool training = true;
  double momentum = 0.1;  // weight of the new batch in the running stats
  double eps = 1e-5;
  FusedActivation activation = FusedActivation::Relu;
  double negative_slope = 0.01;  // LeakyRelu
  bool max_over_points = false;  // see above
};

namespace ops {

// x: (..., C) rows; weight: (O, C) or undefined (then O = C, no linear);
// bias: (O) or undefined (without a weight: added to x, for a product made
// elsewhere); gamma, beta: (O) or undefined;
// running_mean / running_var (O) members, or undefined -> (..., O)
// (max_over_points: x (..., N, C) -> (..., O)).
struct LinearNormAct {
  static constexpr const char* name = "linear_norm_act";
  LinearNormOptions o;
  Tensor running_mean, running_var;  // updated in place in training
  bool keep = true;                  // save for backward (false under no-grad)
  // saved
  Tensor x, w, gamma, beta, z;       // z = x W^T (never the bias: it is in the shift)
  Tensor scale, shift;               // (O) double: xhat = z * scale + shift
  Tensor selected;                   // max_over_points: (groups, O) int32, the row in each group
  bool has_bias = false;
  Tensor forward(const Tensor& input, const Tensor& weight, const Tensor& bias, const Tensor& bn_weight,
                 const Tensor& bn_bias);
  std::vector<Tensor> backward(const Tensor& g, Needs n);
};

}  // namespace ops

// See above. running_mean / running_var are both given or both undefined; in eval
// they are required.
Tensor linear_norm_act(const Tensor& x, const Tensor& weight, const Tensor& bias, const Tensor& bn_weight,
                       const Tensor& bn_bias, Tensor running_mean, Tensor running_var, const LinearNormOptions& o);

}  // namespace geograd
