#include "geograd/ops/index.h"

#include <algorithm>
#include <cmath>

#include "geograd/ops/elementwise.h"
#include "geograd/ops/index_util.h"

namespace geograd {
namespace ops {

namespace {
int checked_dim(const Tensor& x, int dim, const char* op) {
  GEOGRAD_CHECK_SHAPE(x.defined(), op, ": input is undefined");
  const Shape& s = x.shape();
  GEOGRAD_CHECK_SHAPE(s.rank() >= 1 && dim >= -s.rank() && dim < s.rank(), op, ": dim ", dim,
                      " out of range for input ", s.str());
  return dim < 0 ? dim + s.rank() : dim;
}

// src (N, ...) and idx (N): the checks scatter_add and scatter_max share.
void check_scatter(const Tensor& src, const Tensor& idx, int64_t dim_size, const char* op) {
  GEOGRAD_CHECK_SHAPE(src.defined() && src.dim() >= 1, op, ": src must have rank >= 1, got ",
                      src.defined() ? src.shape().str() : "undefined");
  GEOGRAD_CHECK_SHAPE(idx.defined() && idx.dim() == 1 && idx.size(0) == src.size(0), op, ": index ",
                      idx.defined() ? idx.shape().str() : "undefined", " must be 1-D with one entry per row of src ",
                      src.shape().str());
  GEOGRAD_CHECK_SHAPE(dim_size >= 0, op, ": dim_size must be >= 0, got ", dim_size);
  detail::check_indices(idx, dim_size, std::string(op) + " (index)");
}

Shape with_rows(Shape s, int64_t rows) {
  s[0] = rows;
  return s;
}
}  // namespace

// ---------------------------------------------------------------- index_select

Tensor IndexSelect::forward(const Tensor& x, const Tensor& index) {
  dim = checked_dim(x, dim, name);
  in_shape = x.shape();
  GEOGRAD_CHECK_SHAPE(index.defined() && index.dim() == 1, "index_select: index must be 1-D, got ",
                      index.defined() ? index.shape().str() : "undefined");
  detail::check_indices(index, in_shape[dim],
                        "index_select (index into dim " + std::to_string(dim) + " of " + in_shape.str() + ")");
  idx = index;
  Shape os = in_shape;
  os[dim] = index.size(0);
  Tensor out = Tensor::empty(os, x.dtype());
  detail::gather_rows(x, index.data<int32_t>(), in_shape.prod(0, dim), in_shape[dim], os[dim],
                      in_shape.prod(dim + 1, in_shape.rank()), out);
  return out;
}

std::vector<Tensor> IndexSelect::backward(const Tensor& g, Needs) {
  const int64_t D = in_shape[dim], L = idx.size(0);
  const auto rev = detail::ReverseIndex::build(idx.data<int32_t>(), L, D);
  Tensor gx = Tensor::empty(in_shape, g.dtype());
  detail::segment_sum_rows(g, rev, in_shape.prod(0, dim), L, D, in_shape.prod(dim + 1, in_shape.rank()), gx);
  return {gx, Tensor()};
}

// ---------------------------------------------------------------- gather

namespace {
// idx viewed as (outer, L, inner); x offsets of each outer and inner position
// (idx may be smaller than x in the dims other than `dim`).
struct GatherLayout {
  int64_t outer, L, inner, stride;
  std::vector<int64_t> x_outer, x_inner;
  GatherLayout(const Shape& xs, const Shape& is, int dim) {
    std::vector<int64_t> xstride(xs.rank());
    int64_t s = 1;
    for (int d = xs.rank() - 1; d >= 0; --d) xstride[d] = s, s *= xs[d];
    outer = is.prod(0, dim), L = is[dim], inner = is.prod(dim + 1, is.rank()), stride = xstride[dim];
    x_outer = offsets(is, xstride, 0, dim);
    x_inner = offsets(is, xstride, dim + 1, is.rank());
  }
  // x offset of every combination of idx coordinates in dims [b, e), row-major.
  static std::vector<int64_t> offsets(const Shape& is, const std::vector<int64_t>& xstride, int b, int e) {
    std::vector<int64_t> v{0};
    for (int d = b; d < e; ++d) {
      std::vector<int64_t> next;
      next.reserve(v.size() * is[d]);
      for (int64_t base : v)
        for (int64_t i = 0; i < is[d]; ++i) next.push_back(base + i * xstride[d]);
      v.swap(next);
    }
    return v;
  }
};

template <class E>
void gather_elements(const E* x, const int32_t* idx, const GatherLayout& G, E* out) {
  parallel_for(G.outer * G.L, std::max<int64_t>(1, (1 << 14) / std::max<int64_t>(G.inner, 1)),
               [&](int64_t r0, int64_t r1) {
                 for (int64_t r = r0; r < r1; ++r) {
                   const int64_t base = G.x_outer[r / G.L];
                   const int32_t* ir = idx + r * G.inner;
                   E* o = out + r * G.inner;
                   for (int64_t i = 0; i < G.inner; ++i) o[i] = x[base + ir[i] * G.stride + G.x_inner[i]];
                 }
               });
}
}  // namespace

Tensor Gather::forward(const Tensor& x, const Tensor& index) {
  dim = checked_dim(x, dim, name);
  in_shape = x.shape();
  GEOGRAD_CHECK_SHAPE(index.defined() && index.dim() == x.dim(), "gather: index ",
                      index.defined() ? index.shape().str() : "undefined", " must have the rank of the input ",
                      in_shape.str());
  for (int d = 0; d < x.dim(); ++d)
    GEOGRAD_CHECK_SHAPE(d == dim || index.size(d) <= in_shape[d], "gather: index ", index.shape().str(),
                        " is larger than the input ", in_shape.str(), " in dim ", d);
  detail::check_indices(index, in_shape[dim],
                        "gather (index into dim " + std::to_string(dim) + " of " + in_shape.str() + ")");
  idx = index;
  Tensor out = Tensor::empty(index.shape(), x.dtype());
  const GatherLayout G(in_shape, index.shape(), dim);
  if (dtype_size(x.dtype()) == 4)
    gather_elements(static_cast<const int32_t*>(x.raw_data()), index.data<int32_t>(), G,
                    static_cast<int32_t*>(out.raw_data()));
  else
    gather_elements(static_cast<const int64_t*>(x.raw_data()), index.data<int32_t>(), G,
                    static_cast<int64_t*>(out.raw_data()));
  return out;
}

std::vector<Tensor> Gather::backward(const Tensor& g, Needs) {
  Tensor gx = Tensor::zeros(in_shape, g.dtype());
  const GatherLayout G(in_shape, idx.shape(), dim);
  dispatch_floating(g.dtype(), name, [&](auto zero) {
    using T = decltype(zero);
    const T* pg = g.data<T>();
    const int32_t* pi = idx.data<int32_t>();
    T* px = gx.data<T>();
    // Work items (outer row, block of inner columns) own disjoint parts of gx;
    // each adds its l = 0..L-1 contributions in order, so any split gives the
    // same bits. Narrow blocks when inner is small, to have items to share.
    const int64_t kBlock = std::clamp<int64_t>(G.inner / 8, 1, 64);
    const int64_t blocks = (G.inner + kBlock - 1) / kBlock;
    parallel_for(G.outer * blocks, std::max<int64_t>(1, (1 << 14) / (kBlock * std::max<int64_t>(G.L, 1))),
                 [&](int64_t w0, int64_t w1) {
                   for (int64_t w = w0; w < w1; ++w) {
                     const int64_t o = w / blocks, i0 = (w % blocks) * kBlock, i1 = std::min(G.inner, i0 + kBlock);
                     for (int64_t l = 0; l < G.L; ++l) {
                       const int64_t r = (o * G.L + l) * G.inner;
                       for (int64_t i = i0; i < i1; ++i)
                         px[G.x_outer[o] + pi[r + i] * G.stride + G.x_inner[i]] += pg[r + i];
                     }
                   }
                 });
  });
  return {gx, Tensor()};
}

// ---------------------------------------------------------------- scatter_add

Tensor ScatterAdd::forward(const Tensor& src, const Tensor& index) {
  check_scatter(src, index, dim_size, name);
  in_shape = src.shape(), idx = index;
  const int64_t N = src.size(0), inner = in_shape.prod(1, in_shape.rank());
  Tensor out = Tensor::empty(with_rows(in_shape, dim_size), src.dtype());
  const auto rev = detail::ReverseIndex::build(index.data<int32_t>(), N, dim_size);
  detail::segment_sum_rows(src, rev, 1, N, dim_size, inner, out);
  return out;
}

std::vector<Tensor> ScatterAdd::backward(const Tensor& g, Needs) {
  Tensor gs = Tensor::empty(in_shape, g.dtype());
  detail::gather_rows(g, idx.data<int32_t>(), 1, dim_size, in_shape[0], in_shape.prod(1, in_shape.rank()), gs);
  return {gs, Tensor()};
}

// ---------------------------------------------------------------- scatter_max

Tensor ScatterMax::forward(const Tensor& src, const Tensor& index) {
  check_scatter(src, index, dim_size, name);
  in_shape = src.shape();
  const int64_t N = src.size(0), inner = in_shape.prod(1, in_shape.rank());
  Tensor out = Tensor::zeros(with_rows(in_shape, dim_size), src.dtype());
  argmax.assign(dim_size * inner, -1);
  const auto rev = detail::ReverseIndex::build(index.data<int32_t>(), N, dim_size);
  dispatch_floating(src.dtype(), name, [&](auto zero) {
    using T = decltype(zero);
    const T* ps = src.data<T>();
    T* po = out.data<T>();
    const int64_t per_segment = inner * (N / std::max<int64_t>(dim_size, 1) + 1);
    parallel_for(dim_size, std::max<int64_t>(1, (1 << 15) / per_segment), [&](int64_t t0, int64_t t1) {
      for (int64_t t = t0; t < t1; ++t) {
        if (rev.count(t) == 0) continue;
        T* best = po + t * inner;
        int32_t* arg = argmax.data() + t * inner;
        const int64_t first = rev.positions[rev.offsets[t]];
        std::copy(ps + first * inner, ps + (first + 1) * inner, best);
        std::fill(arg, arg + inner, static_cast<int32_t>(first));
        for (int64_t j = rev.offsets[t] + 1; j < rev.offsets[t + 1]; ++j) {
          const int64_t row = rev.positions[j];
          const T* v = ps + row * inner;
          for (int64_t i = 0; i < inner; ++i)  // strict '>' keeps the first arg-max
            if (v[i] > best[i] || (std::isnan(v[i]) && !std::isnan(best[i])))
              best[i] = v[i], arg[i] = static_cast<int32_t>(row);
        }
      }
    });
  });
  return out;
}

std::vector<Tensor> ScatterMax::backward(const Tensor& g, Needs) {
  Tensor gs = Tensor::zeros(in_shape, g.dtype());
  const int64_t inner = in_shape.prod(1, in_shape.rank());
  dispatch_floating(g.dtype(), name, [&](auto zero) {
    using T = decltype(zero);
    const T* pg = g.data<T>();
    T* ps = gs.data<T>();
    // Each source element is the arg-max of at most one output element: plain stores.
    parallel_for(dim_size * inner, 1 << 15, [&](int64_t e0, int64_t e1) {
      for (int64_t e = e0; e < e1; ++e)
        if (argmax[e] >= 0) ps[argmax[e] * inner + e % inner] = pg[e];
    });
  });
  return {gs, Tensor()};
}

}  // namespace ops

Tensor segment_counts(const Tensor& idx, int64_t dim_size, DType dtype) {
  ops::detail::check_indices(idx, dim_size, "segment_counts (index)");
  std::vector<int64_t> count(dim_size, 0);
  const int32_t* p = idx.data<int32_t>();
  for (int64_t i = 0; i < idx.numel(); ++i) ++count[p[i]];
  Tensor out = Tensor::empty(Shape{dim_size}, DType::I64);
  std::copy(count.begin(), count.end(), out.data<int64_t>());
  return dtype == DType::I64 ? out : out.to(dtype);
}

Tensor scatter_mean(const Tensor& src, const Tensor& idx, int64_t dim_size) {
  Tensor sum = scatter_add(src, idx, dim_size);
  Tensor inv = segment_counts(idx, dim_size, src.dtype());
  dispatch_floating(inv.dtype(), "scatter_mean", [&](auto zero) {
    using T = decltype(zero);
    T* p = inv.data<T>();
    for (int64_t t = 0; t < dim_size; ++t) p[t] = T(1) / std::max(p[t], T(1));
  });
  Shape s = src.shape();
  s[0] = dim_size;
  for (int d = 1; d < s.rank(); ++d) s[d] = 1;
  return sum * inv.view_as_shape(s);
}

}  // namespace geograd
