#pragma once
// EdgeConv (DGCNN), fused: edge feature e_ik = [x_j - x_i, x_i] with j = idx[i, k],
// a 1x1 convolution without bias (2C -> C'), BatchNorm over all B*N*k entries,
// LeakyReLU, max over the k neighbours. The reference materialises the
// (B, N, k, 2C) edge tensor; here nothing of size B*N*k*C' is ever stored:
//
//   W [x_j - x_i; x_i] = W1 x_j + (W2 - W1) x_i,   W = [W1 | W2] (C', 2C)
//   so with per-point GEMMs P = X W1^T, Q = X (W2 - W1)^T:   y_ik = P[idx_ik] + Q_i.
//
// Per channel, BN + LeakyReLU is z -> act(a (y - mean) + beta) with a = gamma / sigma.
// act is increasing, so max_k act(a y_k + b) = act(a max_k y + b) for a >= 0 and
// act(a min_k y + b) for a < 0; the sign of a is the sign of gamma. The op keeps
// only the selected k and its y per (point, channel) and recomputes the other
// entries from P and Q in backward. The split into linear() for P/Q (autograd handles the weight and X)
// and one registered op for "BN + act + max over k" keeps the fused op small.
#include "geograd/nn/norm.h"
#include "geograd/points/op_registry.h"

namespace geograd {
namespace ops {

// p, q: (B, N, C') float; idx: (B, N, k) int32 in [0, N) (not differentiable);
// gamma, beta: (C') -> (B, N, C') = max_k leaky_relu(BN(P[b, idx[b, i, k]] + Q[b, i])).
// Training: BN uses the batch statistics over all B*N*k entries (biased variance)
// and, when running_mean/var are defined, updates them as torch does (momentum,
// unbiased variance). Eval: the running statistics. Ties in the max go to the
// smaller k. Deterministic for any thread count (partials per sample, summed in order).
struct EdgeConvMax {
  static constexpr const char* name = "edge_conv_max";
  bool training = true;
  double eps = 1e-5, momentum = 0.1, slope = 0.2;
  Tensor running_mean, running_var;  // (C'), updated in place in training
  // saved by forward
  Tensor p, q, idx, gamma, beta, sel;  // sel (B, N, C') int32: the chosen k
  Tensor ysel;                         // (B, N, C'): y = P[idx] + Q at the chosen k
  Tensor mean, invstd;           // (C') statistics used (batch or running)
  Tensor forward(const Tensor& p, const Tensor& q, const Tensor& idx, const Tensor& gamma, const Tensor& beta);
  std::vector<Tensor> backward(const Tensor& g, Needs n);
};

}  // namespace ops

namespace points {

struct EdgeConvOptions {
  bool training = true;
  double eps = 1e-5, momentum = 0.1, slope = 0.2;
};

// x: (B, N, C), idx: (B, N, k) int32 neighbour table (self included in DGCNN),
// weight: (C', 2C) acting on [x_j - x_i, x_i] (torch's Conv2d weight without the
// 1x1 dims), gamma, beta: (C'); running_mean / running_var (C') may be undefined
// (then eval is refused) -> (B, N, C').
Tensor edge_conv(const Tensor& x, const Tensor& idx, const Tensor& weight, const Tensor& gamma, const Tensor& beta,
                 const Tensor& running_mean, const Tensor& running_var, const EdgeConvOptions& options = {});

// For fused layers that take a BatchNorm module's place: when it is training
// with running statistics, counts the batch in num_batches_tracked and returns
// the momentum to use, as BatchNorm::forward does; otherwise returns 0.
double count_batch(nn::BatchNorm& bn);

// The same with a BatchNorm module's parameters and running statistics, in its
// training mode, counting num_batches_tracked as BatchNorm::forward does.
Tensor edge_conv(const Tensor& x, const Tensor& idx, const Tensor& weight, nn::BatchNorm& bn, double slope = 0.2);

// x: (B, N, C), idx: (B, N, k) -> (B, N, k, C) with out[b, i, k] = x[b, idx[b, i, k]]
// (composite: one index_select over the flattened rows).
Tensor gather_neighbours(const Tensor& x, const Tensor& idx);

// The reference's unfused edge features (B, N, k, 2C) = [x_j - x_i, x_i].
Tensor neighbour_offsets_and_centres(const Tensor& x, const Tensor& idx);

}  // namespace points
}  // namespace geograd
