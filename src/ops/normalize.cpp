// The fused Standardize kernel (see normalize.h for the (P, A, C, B) view).
#include "geograd/ops/normalize.h"

#include <algorithm>
#include <cmath>

#include "geograd/core/parallel.h"

namespace geograd::ops {

namespace {
// Statistics are numbered s = p * C + c. A parallel chunk [s0, s1) is split into
// runs of channels [c0, c1) sharing one p; a run is walked row by row in memory
// order, f(offset, k) getting the start of the B contiguous elements of channel
// c0 + k in row a. Each statistic is accumulated by one thread in a fixed order
// (a, then b), so the result does not depend on the thread count.
template <class F>
void for_each_run(const NormView& v, int64_t s0, int64_t s1, const F& f) {
  for (int64_t s = s0; s < s1;) {
    const int64_t p = s / v.C, c0 = s % v.C, c1 = std::min(v.C, c0 + (s1 - s));
    f(p, c0, c1);
    s += c1 - c0;
  }
}

template <class F>
void visit_rows(const NormView& v, int64_t p, int64_t c0, int64_t c1, const F& f) {
  for (int64_t a = 0; a < v.A; ++a) {
    const int64_t row = (p * v.A + a) * v.C * v.B;
    for (int64_t c = c0; c < c1; ++c) f(row + c * v.B, c - c0);
  }
}

template <class F>
void parallel_stats(const NormView& v, const F& f) {
  const int64_t n = std::max<int64_t>(1, v.A * v.B);
  parallel_for(v.P * v.C, std::max<int64_t>(1, (1 << 15) / n), [&](int64_t s0, int64_t s1) { for_each_run(v, s0, s1, f); });
}

void check_out_param(const Tensor& t, int64_t n, DType dtype, const char* what) {
  GEOGRAD_CHECK_SHAPE(!t.defined() || (t.numel() == n && t.dtype() == dtype), "standardize: ", what, " ",
                      t.shape().str(), " ", dtype_name(t.dtype()), " must hold ", n, " ", dtype_name(dtype),
                      " values");
}
}  // namespace

Tensor Standardize::forward(const Tensor& x) {
  GEOGRAD_CHECK_SHAPE(x.defined(), "standardize: input is undefined");
  GEOGRAD_CHECK_SHAPE(v.P >= 0 && v.A >= 0 && v.C >= 0 && v.B >= 0 && v.P * v.A * v.C * v.B == x.numel(),
                      "standardize: view (", v.P, ", ", v.A, ", ", v.C, ", ", v.B, ") does not fit input ",
                      x.shape().str());
  GEOGRAD_CHECK_SHAPE(v.A * v.B > 0 || x.numel() == 0, "standardize: no elements per statistic in ", x.shape().str());
  GEOGRAD_CHECK_SHAPE(eps >= 0, "standardize: eps must be >= 0, got ", eps);
  const int64_t S = v.P * v.C;
  check_out_param(batch_mean, S, x.dtype(), "batch_mean");
  check_out_param(batch_var, S, x.dtype(), "batch_var");
  Tensor out = Tensor::empty(x.shape(), x.dtype());
  invstd = Tensor::empty(Shape{S}, x.dtype());
  dispatch_floating(x.dtype(), name, [&](auto zero) {
    using T = decltype(zero);
    const T* px = x.data<T>();
    T* py = out.data<T>();
    T* pinv = invstd.data<T>();
    T* pmean = batch_mean.defined() ? batch_mean.data<T>() : nullptr;
    T* pvar = batch_var.defined() ? batch_var.data<T>() : nullptr;
    const double n = static_cast<double>(v.A * v.B);
    parallel_stats(v, [&](int64_t p, int64_t c0, int64_t c1) {
      std::vector<double> mean(c1 - c0, 0.0), sq(c1 - c0, 0.0);
      visit_rows(v, p, c0, c1, [&](int64_t o, int64_t k) {
        double s = 0;
        for (int64_t b = 0; b < v.B; ++b) s += px[o + b];
        mean[k] += s;
      });
      for (double& m : mean) m /= n;
      visit_rows(v, p, c0, c1, [&](int64_t o, int64_t k) {  // two passes: no cancellation
        double s = 0;
        for (int64_t b = 0; b < v.B; ++b) s += (px[o + b] - mean[k]) * (px[o + b] - mean[k]);
        sq[k] += s;
      });
      for (int64_t k = 0; k < c1 - c0; ++k) {
        const int64_t s = p * v.C + c0 + k;
        const double var = sq[k] / n;
        pinv[s] = static_cast<T>(1.0 / std::sqrt(var + eps));
        if (pmean) pmean[s] = static_cast<T>(mean[k]);
        if (pvar) pvar[s] = static_cast<T>(var);
      }
      visit_rows(v, p, c0, c1, [&](int64_t o, int64_t k) {
        const T m = static_cast<T>(mean[k]), is = pinv[p * v.C + c0 + k];
        for (int64_t b = 0; b < v.B; ++b) py[o + b] = (px[o + b] - m) * is;
      });
    });
  });
  xhat = out.detach();
  return out;
}

std::vector<Tensor> Standardize::backward(const Tensor& g, Needs) {
  Tensor gx = Tensor::empty(g.shape(), g.dtype());
  dispatch_floating(g.dtype(), name, [&](auto zero) {
    using T = decltype(zero);
    const T *pg = g.data<T>(), *ph = xhat.data<T>(), *pinv = invstd.data<T>();
    T* po = gx.data<T>();
    const double n = static_cast<double>(v.A * v.B);
    parallel_stats(v, [&](int64_t p, int64_t c0, int64_t c1) {
      std::vector<double> sg(c1 - c0, 0.0), sgh(c1 - c0, 0.0);
      visit_rows(v, p, c0, c1, [&](int64_t o, int64_t k) {
        double a = 0, b2 = 0;
        for (int64_t b = 0; b < v.B; ++b) a += pg[o + b], b2 += pg[o + b] * ph[o + b];
        sg[k] += a, sgh[k] += b2;
      });
      visit_rows(v, p, c0, c1, [&](int64_t o, int64_t k) {
        const T is = pinv[p * v.C + c0 + k], mg = static_cast<T>(sg[k] / n), mgh = static_cast<T>(sgh[k] / n);
        for (int64_t b = 0; b < v.B; ++b) po[o + b] = is * (pg[o + b] - mg - ph[o + b] * mgh);
      });
    });
  });
  return {gx};
}

}  // namespace geograd::ops
