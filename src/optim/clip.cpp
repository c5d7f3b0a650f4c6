#include "geograd/optim/clip.h"

#include <algorithm>

#include "geograd/core/parallel.h"
#include "geograd/optim/optimizer.h"

namespace geograd::optim {

namespace {
constexpr int64_t kChunk = 1 << 14;  // fixed reduction chunk: the sum order ignores the thread count

// Per-chunk partials of f(|g|) (summed, or maxed for the infinity norm), combined in order.
template <class T, class F>
double reduce_abs(const T* g, int64_t n, bool take_max, const F& f) {
  const int64_t chunks = (n + kChunk - 1) / kChunk;
  std::vector<double> partial(chunks, 0.0);
  parallel_for(chunks, 1, [&](int64_t c0, int64_t c1) {
    for (int64_t c = c0; c < c1; ++c) {
      double acc = 0;
      for (int64_t k = c * kChunk, e = std::min(n, (c + 1) * kChunk); k < e; ++k) {
        const double a = f(std::abs(static_cast<double>(g[k])));
        acc = take_max ? std::max(acc, a) : acc + a;
      }
      partial[c] = acc;
    }
  });
  double total = 0;
  for (double p : partial) total = take_max ? std::max(total, p) : total + p;
  return total;
}

std::vector<Tensor> grads_of(const std::vector<Tensor>& params) {
  std::vector<Tensor> out;
  for (const auto& p : params) {
    GEOGRAD_CHECK(p.defined(), "clip_grad: undefined parameter in the list");
    if (p.grad().defined()) out.push_back(p.grad());
  }
  return out;
}

template <class T, class F>
void map_grad(Tensor& g, const F& f) {
  T* p = g.data<T>();
  parallel_for(g.numel(), kOptimGrain, [&](int64_t b, int64_t e) {
    for (int64_t k = b; k < e; ++k) p[k] = f(p[k]);
  });
}
}  // namespace

double clip_grad_norm(const std::vector<Tensor>& params, double max_norm, double norm_type, bool error_if_nonfinite) {
  GEOGRAD_CHECK(norm_type > 0, "clip_grad_norm: norm_type must be positive or INFINITY, got ", norm_type);
  GEOGRAD_CHECK(max_norm >= 0, "clip_grad_norm: negative max_norm ", max_norm);
  std::vector<Tensor> grads = grads_of(params);
  const bool inf = std::isinf(norm_type);
  double total = 0;
  for (const auto& g : grads) {
    const double part = dispatch_floating(g.dtype(), "clip_grad_norm", [&](auto zero) {
      using T = decltype(zero);
      if (inf) return reduce_abs(g.data<T>(), g.numel(), true, [](double a) { return a; });
      if (norm_type == 2) return reduce_abs(g.data<T>(), g.numel(), false, [](double a) { return a * a; });
      return reduce_abs(g.data<T>(), g.numel(), false, [norm_type](double a) { return std::pow(a, norm_type); });
    });
    total = inf ? std::max(total, part) : total + part;
  }
  if (!inf) total = norm_type == 2 ? std::sqrt(total) : std::pow(total, 1.0 / norm_type);
  GEOGRAD_CHECK(!error_if_nonfinite || std::isfinite(total), "clip_grad_norm: the total gradient norm is ", total,
                " (a gradient holds NaN or infinity)");
  const double coef = max_norm / (total + 1e-6);
  if (!(coef < 1.0) && std::isfinite(total)) return total;  // torch scales by min(coef, 1): 1 changes nothing
  for (auto& g : grads)
    dispatch_floating(g.dtype(), "clip_grad_norm", [&](auto zero) {
      using T = decltype(zero);
      const T c = T(coef);
      map_grad<T>(g, [c](T v) { return v * c; });
    });
  return total;
}

void clip_grad_value(const std::vector<Tensor>& params, double clip_value) {
  GEOGRAD_CHECK(clip_value >= 0, "clip_grad_value: negative clip value ", clip_value);
  for (auto& g : grads_of(params))
    dispatch_floating(g.dtype(), "clip_grad_value", [&](auto zero) {
      using T = decltype(zero);
      const T hi = T(clip_value);
      map_grad<T>(g, [hi](T v) { return std::clamp(v, -hi, hi); });
    });
}

}  // namespace geograd::optim
