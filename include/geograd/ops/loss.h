#pragma once
// Losses, as composites of registered ops, with torch's semantics. Reductions are
// mean (default) or sum. Classification is channels-last: logits (N, C) with
// target (N), or (N, S, C) with target (N, S) for segmentation, equivalent to
// torch's (N, C, S) layout.
#include "geograd/tensor/tensor.h"

namespace geograd {

enum class Reduction { Mean, Sum };

// Class weights are constants (no gradient reaches them, as in torch).
struct NllLossOptions {
  Tensor weights;  // (C) per-class weights, or undefined (all 1)
  int32_t ignore_index = -100;
  Reduction reduction = Reduction::Mean;
};

struct CrossEntropyOptions {
  Tensor weights;  // (C) per-class weights, or undefined (all 1)
  int32_t ignore_index = -100;
  double label_smoothing = 0;  // in [0, 1]
  Reduction reduction = Reduction::Mean;
};

// logp: (N, C) or (N, S, C) log-probabilities; target: (N) or (N, S) int32 in
// [0, C) or ignore_index. Mean = sum_i w[t_i] * -logp[i, t_i] / sum_i w[t_i] over
// rows not ignored (NaN when every row is ignored, as torch).
Tensor nll_loss(const Tensor& logp, const Tensor& target, const NllLossOptions& options = {});

// nll_loss of log_softmax(logits) mixed with label smoothing eps, exactly as torch:
//   (1 - eps) * nll + eps / C * sum_i sum_c w[c] * -logp[i, c] / D
// over rows not ignored, with D = sum_i w[t_i] (weights given) or the row count
// (no weights) for mean, D = 1 for sum.
Tensor cross_entropy(const Tensor& logits, const Tensor& target, const CrossEntropyOptions& options = {});

// The element-wise losses below take pred and target of the same shape and dtype.

// (pred - target)^2.
Tensor mse_loss(const Tensor& pred, const Tensor& target, Reduction reduction = Reduction::Mean);
// |pred - target|.
Tensor l1_loss(const Tensor& pred, const Tensor& target, Reduction reduction = Reduction::Mean);
// 0.5 d^2 / beta where |d| < beta, |d| - 0.5 beta elsewhere (l1 for beta = 0).
Tensor smooth_l1_loss(const Tensor& pred, const Tensor& target, double beta = 1.0,
                      Reduction reduction = Reduction::Mean);
// (1 - y) x + (1 + (pos_weight - 1) y) log(1 + e^-x), stable for any x;
// pos_weight (broadcastable to logits, e.g. (C)) may be undefined.
Tensor bce_with_logits(const Tensor& logits, const Tensor& target, const Tensor& pos_weight = Tensor(),
                       Reduction reduction = Reduction::Mean);
// DeepSDF: |clamp(pred, -delta, delta) - clamp(target, -delta, delta)|.
Tensor clamped_l1_loss(const Tensor& pred, const Tensor& target, double delta,
                       Reduction reduction = Reduction::Mean);

}  // namespace geograd
