#include "geograd/graph/segment_softmax.h"

#include <algorithm>
#include <cmath>

#include "geograd/core/parallel.h"

namespace geograd::ops {

namespace {
// Calls f(first entry, end entry) for each row of a in parallel.
template <class F>
void for_each_row(const graph::CsrGraph& a, int64_t heads, const F& f) {
  const int32_t* off = a.offsets().data<int32_t>();
  const int64_t N = a.num_nodes(), per_row = std::max<int64_t>(1, a.num_edges() / std::max<int64_t>(N, 1) * heads);
  parallel_for(N, std::max<int64_t>(1, 4096 / per_row), [&](int64_t i0, int64_t i1) {
    for (int64_t i = i0; i < i1; ++i) f(off[i], off[i + 1]);
  });
}
}  // namespace

Tensor SegmentSoftmax::forward(const Tensor& s) {
  const int64_t E = a.num_edges();
  GEOGRAD_CHECK_SHAPE(s.defined() && (s.dim() == 1 || s.dim() == 2) && s.size(0) == E,
                      "segment_softmax: scores must be (E) or (E, H) with E = ", E, " edges, got ",
                      s.defined() ? s.shape().str() : "undefined");
  const int64_t H = s.dim() == 2 ? s.size(1) : 1;
  Tensor y = Tensor::empty(s.shape(), s.dtype());
  dispatch_floating(s.dtype(), name, [&](auto zero) {
    using T = decltype(zero);
    const T* ps = s.data<T>();
    T* py = y.data<T>();
    for_each_row(a, H, [&](int64_t e0, int64_t e1) {
      for (int64_t h = 0; h < H; ++h) {
        T m = -INFINITY;
        for (int64_t e = e0; e < e1; ++e) m = std::max(m, ps[e * H + h]);
        T sum = T(0);
        for (int64_t e = e0; e < e1; ++e) sum += py[e * H + h] = std::exp(ps[e * H + h] - m);
        for (int64_t e = e0; e < e1; ++e) py[e * H + h] /= sum;
      }
    });
  });
  out = y.detach();
  return y;
}

std::vector<Tensor> SegmentSoftmax::backward(const Tensor& g, Needs need) {
  if (!need[0]) return {Tensor()};
  const int64_t H = out.dim() == 2 ? out.size(1) : 1;
  Tensor gs = Tensor::empty(out.shape(), g.dtype());
  dispatch_floating(g.dtype(), name, [&](auto zero) {
    using T = decltype(zero);
    const T *pg = g.data<T>(), *py = out.data<T>();
    T* po = gs.data<T>();
    for_each_row(a, H, [&](int64_t e0, int64_t e1) {
      for (int64_t h = 0; h < H; ++h) {
        T dot = T(0);
        for (int64_t e = e0; e < e1; ++e) dot += pg[e * H + h] * py[e * H + h];
        for (int64_t e = e0; e < e1; ++e) po[e * H + h] = py[e * H + h] * (pg[e * H + h] - dot);
      }
    });
  });
  return {gs};
}

}  // namespace geograd::ops
