#include "geograd/ops/loss.h"

#include "geograd/ops/activation.h"
#include "geograd/ops/index.h"
#include "geograd/ops/shape.h"
#include "geograd/ops/where.h"

namespace geograd {

namespace {
Tensor reduce(const Tensor& l, Reduction r) { return r == Reduction::Mean ? mean(l) : sum(l); }

std::string str(const Tensor& t) { return t.defined() ? t.shape().str() : "undefined"; }

void check_pair(const Tensor& pred, const Tensor& target, const char* op) {
  GEOGRAD_CHECK_SHAPE(pred.defined() && target.defined() && pred.shape() == target.shape(), op, ": pred ", str(pred),
                      " and target ", str(target), " must have the same shape");
  GEOGRAD_CHECK_SHAPE(pred.dtype() == target.dtype(), op, ": pred is ", dtype_name(pred.dtype()), ", target is ",
                      dtype_name(target.dtype()));
}

// Constants of a classification loss over R rows of C class scores.
struct Targets {
  int64_t R = 0, C = 0;
  Tensor safe;    // (R, 1) int32: the target class, 0 where ignored (a valid gather index)
  Tensor weight;  // (R): the target's class weight, 0 where ignored
  Tensor keep;    // (R): 1, 0 where ignored
  double weight_sum = 0, kept = 0;
};

Targets make_targets(const Tensor& scores, const Tensor& target, const Tensor& weights, int32_t ignore,
                     const char* op) {
  GEOGRAD_CHECK_SHAPE(scores.defined() && (scores.dim() == 2 || scores.dim() == 3) && is_floating(scores.dtype()),
                      op, ": scores must be float (N, C) or (N, S, C), got ", str(scores));
  bool fits = target.defined() && target.dim() == scores.dim() - 1;
  for (int d = 0; fits && d < target.dim(); ++d) fits = target.size(d) == scores.size(d);
  GEOGRAD_CHECK_SHAPE(fits, op, ": target ", str(target), " does not fit scores ", scores.shape().str(),
                      " (expected their shape without the last dim)");
  GEOGRAD_CHECK_SHAPE(target.dtype() == DType::I32, op, ": target must be int32, got ", dtype_name(target.dtype()));
  Targets t;
  t.C = scores.size(-1), t.R = target.numel();
  GEOGRAD_CHECK_SHAPE(!weights.defined() || (weights.dim() == 1 && weights.size(0) == t.C &&
                                             weights.dtype() == scores.dtype()),
                      op, ": weights ", str(weights), " must be (", t.C, ") ", dtype_name(scores.dtype()));
  t.safe = Tensor::empty(Shape{t.R, 1}, DType::I32);
  t.weight = Tensor::empty(Shape{t.R}, DType::F64);
  t.keep = Tensor::empty(Shape{t.R}, DType::F64);
  const Tensor w = weights.defined() ? weights.to(DType::F64) : Tensor();
  const int32_t* pt = target.data<int32_t>();
  for (int64_t i = 0; i < t.R; ++i) {
    const bool ignored = pt[i] == ignore;
    GEOGRAD_CHECK_SHAPE(ignored || (pt[i] >= 0 && pt[i] < t.C), op, ": target class ", pt[i], " at position ", i,
                        " is out of range [0, ", t.C, ") and is not ignore_index (", ignore, ")");
    t.safe.data<int32_t>()[i] = ignored ? 0 : pt[i];
    const double wi = ignored ? 0.0 : (w.defined() ? w.data<double>()[pt[i]] : 1.0);
    t.weight.data<double>()[i] = wi;
    t.keep.data<double>()[i] = ignored ? 0.0 : 1.0;
    t.weight_sum += wi;
    t.kept += ignored ? 0.0 : 1.0;
  }
  t.weight = t.weight.to(scores.dtype()), t.keep = t.keep.to(scores.dtype());
  return t;
}

// sum_i weight_i * -logp[i, t_i], logp as (R, C).
Tensor weighted_nll_sum(const Tensor& logp, const Targets& t) {
  return -sum(reshape(gather(logp, 1, t.safe), {-1}) * t.weight);
}

// Integer mask of |x| < bound (no graph).
Tensor below(const Tensor& x, double bound) {
  Tensor m = Tensor::empty(x.shape(), DType::I32);
  dispatch_floating(x.dtype(), "smooth_l1_loss", [&](auto zero) {
    using T = decltype(zero);
    const T* p = x.data<T>();
    for (int64_t i = 0; i < x.numel(); ++i) m.data<int32_t>()[i] = p[i] < T(bound);
  });
  return m;
}
}  // namespace

Tensor nll_loss(const Tensor& logp, const Tensor& target, const NllLossOptions& o) {
  const Targets t = make_targets(logp, target, o.weights, o.ignore_index, "nll_loss");
  const Tensor s = weighted_nll_sum(reshape(logp, {t.R, t.C}), t);
  return o.reduction == Reduction::Mean ? s * (1.0 / t.weight_sum) : s;
}

Tensor cross_entropy(const Tensor& logits, const Tensor& target, const CrossEntropyOptions& o) {
  const Targets t = make_targets(logits, target, o.weights, o.ignore_index, "cross_entropy");
  const double eps = o.label_smoothing;
  GEOGRAD_CHECK_SHAPE(eps >= 0 && eps <= 1, "cross_entropy: label_smoothing must be in [0, 1], got ", eps);
  const bool mean = o.reduction == Reduction::Mean;
  const Tensor logp = log_softmax(reshape(logits, {t.R, t.C}), 1);
  const Tensor nll = weighted_nll_sum(logp, t) * ((1 - eps) / (mean ? t.weight_sum : 1.0));
  if (eps == 0) return nll;
  const Tensor per_class = o.weights.defined() ? logp * o.weights.detach() : logp;
  const Tensor smooth = -sum(sum(per_class, {1}) * t.keep);
  const double denom = mean ? (o.weights.defined() ? t.weight_sum : t.kept) : 1.0;
  return nll + smooth * (eps / static_cast<double>(t.C) / denom);
}

Tensor mse_loss(const Tensor& pred, const Tensor& target, Reduction r) {
  check_pair(pred, target, "mse_loss");
  return reduce(square(pred - target), r);
}

Tensor l1_loss(const Tensor& pred, const Tensor& target, Reduction r) {
  check_pair(pred, target, "l1_loss");
  return reduce(abs(pred - target), r);
}

Tensor smooth_l1_loss(const Tensor& pred, const Tensor& target, double beta, Reduction r) {
  check_pair(pred, target, "smooth_l1_loss");
  GEOGRAD_CHECK_SHAPE(beta >= 0, "smooth_l1_loss: beta must be >= 0, got ", beta);
  if (beta == 0) return l1_loss(pred, target, r);
  const Tensor d = pred - target, ad = abs(d);
  return reduce(where(below(ad, beta), square(d) * (0.5 / beta), ad - 0.5 * beta), r);
}

Tensor bce_with_logits(const Tensor& logits, const Tensor& target, const Tensor& pos_weight, Reduction r) {
  check_pair(logits, target, "bce_with_logits");
  const Tensor sp = softplus(-logits);  // log(1 + e^-x)
  const Tensor linear_part = (1.0 - target) * logits;
  if (!pos_weight.defined()) return reduce(linear_part + sp, r);
  GEOGRAD_CHECK_SHAPE(broadcast_shapes(pos_weight.shape(), logits.shape(), "bce_with_logits") == logits.shape(),
                      "bce_with_logits: pos_weight ", pos_weight.shape().str(), " does not broadcast to logits ",
                      logits.shape().str());
  return reduce(linear_part + ((pos_weight - 1.0) * target + 1.0) * sp, r);
}

Tensor clamped_l1_loss(const Tensor& pred, const Tensor& target, double delta, Reduction r) {
  check_pair(pred, target, "clamped_l1_loss");
  GEOGRAD_CHECK_SHAPE(delta > 0, "clamped_l1_loss: delta must be > 0, got ", delta);
  return reduce(abs(clamp(pred, -delta, delta) - clamp(target, -delta, delta)), r);
}

}  // namespace geograd
