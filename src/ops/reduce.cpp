#include "geograd/ops/reduce.h"

#include <algorithm>
#include <limits>
#include <optional>

namespace geograd {

namespace {
std::vector<bool> reduced_mask(const Shape& in, const std::vector<int>& dims) {
  std::vector<bool> red(in.rank(), dims.empty());
  for (int d : dims) {
    const int k = in.wrap_dim(d);
    GEOGRAD_CHECK_SHAPE(!red[k], "reduction: dimension ", d, " given twice");
    red[k] = true;
  }
  return red;
}
// A reduction over consecutive dims seen as x (outer, R, inner), reducing R: when
// inner > 1, walking rows of `inner` contiguous values in memory order is much
// faster than striding through each output's R values (max over the points of
// (B, N, C) features). The results are the same bits: each output still
// combines its values in the order r = 0, 1, ...
struct BlockLayout {
  int64_t outer = 1, reduced = 1, inner = 1;
};

std::optional<BlockLayout> block_layout(const Shape& in, const std::vector<bool>& red) {
  int first = -1, last = -1;
  for (int i = 0; i < in.rank(); ++i)
    if (red[i]) {
      if (first < 0) first = i;
      else if (last != i - 1) return std::nullopt;
      last = i;
    }
  if (first < 0) return std::nullopt;
  BlockLayout b;
  for (int i = 0; i < in.rank(); ++i) (i < first ? b.outer : i <= last ? b.reduced : b.inner) *= in[i];
  if (b.inner == 1) return std::nullopt;
  return b;
}

// Calls f(o, i0, i1) over chunks of the inner range of every outer index, in parallel.
template <class F>
void for_each_inner_chunk(const BlockLayout& b, const F& f) {
  const int64_t chunk = 256, chunks = (b.inner + chunk - 1) / chunk;
  const int64_t grain = std::max<int64_t>(1, (1 << 14) / std::max<int64_t>(1, b.reduced * chunk));
  parallel_for(b.outer * chunks, grain, [&](int64_t t0, int64_t t1) {
    for (int64_t t = t0; t < t1; ++t) {
      const int64_t o = t / chunks, i0 = (t % chunks) * chunk;
      f(o, i0, std::min(b.inner, i0 + chunk));
    }
  });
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
  if (const auto b = block_layout(in_shape, reduced_mask(in_shape, dims))) {
    dispatch_floating(x.dtype(), name, [&](auto zero) {
      using T = decltype(zero);
      const T* px = x.data<T>();
      T* po = out.data<T>();
      for_each_inner_chunk(*b, [&](int64_t o, int64_t i0, int64_t i1) {
        T* acc = po + o * b->inner;
        std::fill(acc + i0, acc + i1, T(0));
        for (int64_t r = 0; r < b->reduced; ++r) {
          const T* row = px + (o * b->reduced + r) * b->inner;
          for (int64_t i = i0; i < i1; ++i) acc[i] += row[i];
        }
      });
    });
    return out;
  }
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
  // strict comparison keeps the first winner; NaN wins, as in torch
  auto better = [](auto sign, auto candidate, auto best) {
    return (sign * candidate > sign * best || std::isnan(candidate)) && !std::isnan(best);
  };
  if (const auto b = block_layout(in_shape, reduced_mask(in_shape, dims))) {
    dispatch_floating(x.dtype(), name, [&](auto zero) {
      using T = decltype(zero);
      const T* px = x.data<T>();
      T* po = out.data<T>();
      const T sign = is_max ? T(1) : T(-1);
      for_each_inner_chunk(*b, [&](int64_t o, int64_t i0, int64_t i1) {
        T* best = po + o * b->inner;
        int64_t* arg = argext.data() + o * b->inner;
        const T* row0 = px + o * b->reduced * b->inner;
        for (int64_t i = i0; i < i1; ++i) best[i] = row0[i], arg[i] = 0;
        for (int64_t r = 1; r < b->reduced; ++r) {
          const T* row = row0 + r * b->inner;
          for (int64_t i = i0; i < i1; ++i)
            if (better(sign, row[i], best[i])) best[i] = row[i], arg[i] = r;
        }
        for (int64_t i = i0; i < i1; ++i) arg[i] = (o * b->reduced + arg[i]) * b->inner + i;
      });
    });
    return out;
  }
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
          if (better(sign, px[idx], px[best])) best = idx;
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
