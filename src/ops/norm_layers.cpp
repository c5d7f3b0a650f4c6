// batch_norm, group_norm, instance_norm and layer_norm: views for the fused
// FusedNorm op (normalize.h), the affine over the last dim.
#include "geograd/ops/normalize.h"

namespace geograd {

namespace {
void check_param(const Tensor& p, int64_t C, const Tensor& x, const char* op, const char* what) {
  GEOGRAD_CHECK_SHAPE(!p.defined() || (p.dim() == 1 && p.size(0) == C && p.dtype() == x.dtype()), op, ": ", what,
                      " ", p.defined() ? p.shape().str() : "", " ", p.defined() ? dtype_name(p.dtype()) : "",
                      " must be (", C, ") ", dtype_name(x.dtype()), " for input ", x.shape().str());
}

void check_affine(const Tensor& weight, const Tensor& bias, int64_t C, const Tensor& x, const char* op) {
  check_param(weight, C, x, op, "weight");
  check_param(bias, C, x, op, "bias");
}

void check_rank3(const Tensor& x, const char* op) {
  GEOGRAD_CHECK_SHAPE(x.defined() && x.dim() == 3, op, ": input must be (B, N, C), got ",
                      x.defined() ? x.shape().str() : "undefined");
}
}  // namespace

Tensor batch_norm(const Tensor& x, Tensor running_mean, Tensor running_var, const Tensor& weight,
                  const Tensor& bias, bool training, double momentum, double eps, const NormFusion& fused) {
  GEOGRAD_CHECK_SHAPE(x.defined() && (x.dim() == 2 || x.dim() == 3), "batch_norm: input must be (N, C) or (B, N, C), got ",
                      x.defined() ? x.shape().str() : "undefined");
  const int64_t C = x.size(-1), n = x.numel() / std::max<int64_t>(C, 1);
  GEOGRAD_CHECK_SHAPE(running_mean.defined() == running_var.defined(),
                      "batch_norm: give both running_mean and running_var, or neither");
  check_param(running_mean, C, x, "batch_norm", "running_mean");
  check_param(running_var, C, x, "batch_norm", "running_var");
  check_affine(weight, bias, C, x, "batch_norm");
  const bool have_running = running_mean.defined();
  if (!training && have_running)
    return fused_norm(x, {1, n, C, 1}, weight, bias, eps, fused, {running_mean.detach(), running_var.detach(), true});
  GEOGRAD_CHECK_SHAPE(n > 1, "batch_norm: expected more than 1 value per channel when training, got input ",
                      x.shape().str());
  Tensor mean, var;
  if (have_running) {
    mean = Tensor::empty(Shape{C}, x.dtype());
    var = Tensor::empty(Shape{C}, x.dtype());
  }
  const Tensor y = fused_norm(x, {1, n, C, 1}, weight, bias, eps, fused, {mean, var, false});
  if (have_running) {
    const double unbiased = static_cast<double>(n) / static_cast<double>(n - 1);
    dispatch_floating(x.dtype(), "batch_norm", [&](auto zero) {
      using T = decltype(zero);
      T *rm = running_mean.data<T>(), *rv = running_var.data<T>();
      const T *bm = mean.data<T>(), *bv = var.data<T>();
      for (int64_t c = 0; c < C; ++c) {
        rm[c] = static_cast<T>((1 - momentum) * rm[c] + momentum * bm[c]);
        rv[c] = static_cast<T>((1 - momentum) * rv[c] + momentum * bv[c] * unbiased);
      }
    });
  }
  return y;
}

Tensor group_norm(const Tensor& x, int64_t groups, const Tensor& weight, const Tensor& bias, double eps,
                  const NormFusion& fused) {
  check_rank3(x, "group_norm");
  const int64_t C = x.size(2);
  GEOGRAD_CHECK_SHAPE(groups >= 1 && C % groups == 0, "group_norm: ", C, " channels of input ", x.shape().str(),
                      " do not split into ", groups, " groups");
  check_affine(weight, bias, C, x, "group_norm");
  return fused_norm(x, {x.size(0), x.size(1), groups, C / groups}, weight, bias, eps, fused);
}

Tensor instance_norm(const Tensor& x, const Tensor& weight, const Tensor& bias, double eps, const NormFusion& fused) {
  check_rank3(x, "instance_norm");
  GEOGRAD_CHECK_SHAPE(x.size(1) > 1, "instance_norm: expected more than 1 point per sample, got input ",
                      x.shape().str());
  check_affine(weight, bias, x.size(2), x, "instance_norm");
  return fused_norm(x, {x.size(0), x.size(1), x.size(2), 1}, weight, bias, eps, fused);
}

Tensor layer_norm(const Tensor& x, const Tensor& weight, const Tensor& bias, double eps, const NormFusion& fused) {
  GEOGRAD_CHECK_SHAPE(x.defined() && x.dim() >= 1, "layer_norm: input must have rank >= 1");
  const int64_t D = x.size(-1);
  check_affine(weight, bias, D, x, "layer_norm");
  return fused_norm(x, {1, 1, x.numel() / std::max<int64_t>(D, 1), D}, weight, bias, eps, fused);
}

}  // namespace geograd
