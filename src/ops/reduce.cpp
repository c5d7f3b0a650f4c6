#include "geograd/ops/reduce.h"

#include <algorithm>
#include <limits>

namespace geograd {

namespace {
std::vector<bool> reduced_mask(const Shape& in, const std::vector<int>& dims) {
  std::vector<bool> red(in.rank(), dims.empty());
  for (int d : dims) {
    const int k = in.normalize_dim(d);
    GEOGRAD_CHECK_SHAPE(!red[k], "reduction: dimension ", d, " given twice");
    red[k] = true;
  }
  return red;
}
}  // namespace

int64_t reduced_count(const Shape& s, const std::vector<int>& dims) {
  const std::vector<bool> red = reduced_mask(s, dims);
  int64_t n = 1;
  for (int i = 0; i < s.rank(); ++i)
    if (red[i]) n *= s[i];
  return n;
}

namespace ops {

ReduceLayout ReduceLayout::make(const Shape& in, std::vector<int> dims, bool keepdim) {
  const std::vector<bool> red = reduced_mask(in, dims);
  ReduceLayout L;
  std::vector<int64_t> stride(in.rank());
  int64_t s = 1;
  for (int i = in.rank() - 1; i >= 0; --i) stride[i] = s, s *= in[i];
  std::vector<int> kept_dims, red_dims;
  for (int i = 0; i < in.rank(); ++i) {
    (red[i] ? red_dims : kept_dims).push_back(i);
    L.keep_shape.push_back(red[i] ? 1 : in[i]);
    if (!red[i] || keepdim) L.out_shape.push_back(red[i] ? 1 : in[i]);
  }
  // Offsets of every combination of reduced indices, then the base of every output.
  auto enumerate = [&](const std::vector<int>& ds, std::vector<int64_t>& outv) {
    outv.assign(1, 0);
    for (int d : ds) {
      std::vector<int64_t> next;
      next.reserve(outv.size() * in[d]);
      for (int64_t o : outv)
        for (int64_t i = 0; i < in[d]; ++i) next.push_back(o + i * stride[d]);
      outv.swap(next);
    }
  };
  enumerate(red_dims, L.offsets);
  enumerate(kept_dims, L.base);
  return L;
}

Tensor Sum::forward(const Tensor& x) {
  in_shape = x.shape();
  const ReduceLayout L = ReduceLayout::make(in_shape, dims, keepdim);
  keep_shape = L.keep_shape;
  Tensor out = Tensor::empty(L.out_shape, x.dtype());
  dispatch_floating(x.dtype(), name, [&](auto zero) {
    using T = decltype(zero);
    const T* px = x.data<T>();
    T* po = out.data<T>();
    const int64_t nout = static_cast<int64_t>(L.base.size()), nred = static_cast<int64_t>(L.offsets.size());
    const bool contiguous = nred == 0 || L.offsets.back() == nred - 1;
    parallel_for(nout, std::max<int64_t>(1, (1 << 14) / std::max<int64_t>(nred, 1)), [&](int64_t o0, int64_t o1) {
      for (int64_t o = o0; o < o1; ++o) {
        const T* p = px + L.base[o];
        T acc = 0;
        if (contiguous)
          for (int64_t r = 0; r < nred; ++r) acc += p[r];
        else
          for (int64_t r = 0; r < nred; ++r) acc += p[L.offsets[r]];
        po[o] = acc;
      }
    });
  });
  return out;
}

std::vector<Tensor> Sum::backward(const Tensor& g, Needs) {
  // Broadcast g (as keep_shape) back over the input shape.
  Tensor gk = g.view_as_shape(keep_shape);
  Tensor out = Tensor::empty(in_shape, g.dtype());
  dispatch_floating(g.dtype(), name, [&](auto zero) {
    using T = decltype(zero);
    Tensor zeros = Tensor::zeros(Shape{}, g.dtype());
    kernels::broadcast_binary<T>(gk, zeros, out, [](T a, T) { return a; });
  });
  return {out};
}

Tensor MaxMin::forward(const Tensor& x) {
  in_shape = x.shape();
  const ReduceLayout L = ReduceLayout::make(in_shape, dims, keepdim);
  const int64_t nout = static_cast<int64_t>(L.base.size()), nred = static_cast<int64_t>(L.offsets.size());
  GEOGRAD_CHECK_SHAPE(nred > 0, is_max ? "max" : "min", ": reducing over an empty dimension of ", in_shape.str());
  Tensor out = Tensor::empty(L.out_shape, x.dtype());
  argext.resize(nout);
  dispatch_floating(x.dtype(), name, [&](auto zero) {
    using T = decltype(zero);
    const T* px = x.data<T>();
    T* po = out.data<T>();
    const T sign = is_max ? T(1) : T(-1);
    parallel_for(nout, std::max<int64_t>(1, (1 << 14) / nred), [&](int64_t o0, int64_t o1) {
      for (int64_t o = o0; o < o1; ++o) {
        int64_t best = L.base[o] + L.offsets[0];
        for (int64_t r = 1; r < nred; ++r) {
          const int64_t idx = L.base[o] + L.offsets[r];
          // strict comparison keeps the first winner; NaN wins, as in torch
          if (sign * px[idx] > sign * px[best] || std::isnan(px[idx])) {
            if (!std::isnan(px[best])) best = idx;
          }
        }
        argext[o] = best;
        po[o] = px[best];
      }
    });
  });
  return out;
}

std::vector<Tensor> MaxMin::backward(const Tensor& g, Needs) {
  Tensor out = Tensor::zeros(in_shape, g.dtype());
  dispatch_floating(g.dtype(), name, [&](auto zero) {
    using T = decltype(zero);
    const T* pg = g.data<T>();
    T* po = out.data<T>();
    for (size_t o = 0; o < argext.size(); ++o) po[argext[o]] += pg[o];
  });
  return {out};
}

}  // namespace ops
}  // namespace geograd
