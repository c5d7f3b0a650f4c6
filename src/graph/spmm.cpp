#include "geograd/graph/spmm.h"

#include <Eigen/Core>
#include <algorithm>

#include "geograd/core/parallel.h"

namespace geograd {
namespace ops {

namespace {
int64_t heads_of(const Tensor& values) { return values.dim() == 2 ? values.size(1) : 1; }

// o[c] = sum over items k in [k0, k1) of weight(k) * src(k)[c] for the blocks of W
// columns from c on that end by c1; returns where they stop. Each block is summed in
// an Eigen array of fixed size, which stays in registers (a plain loop over the items
// lets GCC vectorise across them with gathers instead), and o is written once.
template <int W, class T, class Src, class Weight>
int64_t block_sums(T* o, int64_t c, int64_t c1, int64_t k0, int64_t k1, const Src& src, const Weight& weight) {
  using Block = Eigen::Array<T, W, 1>;
  for (; c + W <= c1; c += W) {
    Block acc = Block::Zero();
    for (int64_t k = k0; k < k1; ++k) acc += weight(k) * Eigen::Map<const Block>(src(k) + c);
    Eigen::Map<Block>(o + c) = acc;
  }
  return c;
}

// o[c] = sum over items k in [k0, k1) of weight(k) * src(k)[c], for c in [c0, c1):
// blocks of four AVX registers, then of one, then single columns.
template <class T, class Src, class Weight>
void weighted_row_sum(T* o, int64_t c0, int64_t c1, int64_t k0, int64_t k1, const Src& src, const Weight& weight) {
  constexpr int R = 32 / sizeof(T);
  int64_t c = block_sums<4 * R>(o, c0, c1, k0, k1, src, weight);
  c = block_sums<R>(o, c, c1, k0, k1, src, weight);
  block_sums<1>(o, c, c1, k0, k1, src, weight);
}

// Rows per task: enough multiply-adds (about 16k) to pay for a thread.
int64_t row_grain(int64_t edges, int64_t nodes, int64_t features) {
  return std::max<int64_t>(1, 16384 / std::max<int64_t>(1, edges / std::max<int64_t>(nodes, 1) * features));
}
}  // namespace

Tensor Spmm::forward(const Tensor& v, const Tensor& in) {
  const int64_t N = a.num_nodes(), E = a.num_edges();
  GEOGRAD_CHECK_SHAPE(in.defined() && in.dim() == 2 && in.size(0) == N, "spmm: x must be (N, F) with N = ", N,
                      " nodes, got ", in.defined() ? in.shape().str() : "undefined");
  GEOGRAD_CHECK_SHAPE(v.defined() && (v.dim() == 1 || v.dim() == 2) && v.size(0) == E && v.dtype() == in.dtype(),
                      "spmm: values must be (E) or (E, H) with E = ", E, " edges and x's dtype ",
                      dtype_name(in.dtype()), ", got ",
                      v.defined() ? v.shape().str() + " " + dtype_name(v.dtype()) : "undefined");
  const int64_t H = heads_of(v), F = in.size(1), C = H > 0 ? F / H : 0;
  GEOGRAD_CHECK_SHAPE(H >= 1 && F % H == 0, "spmm: ", F, " features do not split into ", H, " heads");
  values = v, x = in;
  Tensor out = Tensor::empty(Shape{N, F}, in.dtype());
  const int32_t *off = a.offsets().data<int32_t>(), *col = a.columns().data<int32_t>();
  dispatch_floating(in.dtype(), name, [&](auto zero) {
    using T = decltype(zero);
    const T *pv = v.data<T>(), *px = in.data<T>();
    T* po = out.data<T>();
    parallel_for(N, row_grain(E, N, F), [&](int64_t i0, int64_t i1) {
      for (int64_t i = i0; i < i1; ++i)
        for (int64_t h = 0; h < H; ++h)
          weighted_row_sum(
              po + i * F, h * C, (h + 1) * C, off[i], off[i + 1],
              [&](int64_t e) { return px + static_cast<int64_t>(col[e]) * F; }, [&](int64_t e) { return pv[e * H + h]; });
    });
  });
  return out;
}

std::vector<Tensor> Spmm::backward(const Tensor& g, Needs need) {
  const int64_t N = a.num_nodes(), E = a.num_edges(), H = heads_of(values), F = x.size(1), C = F / H;
  const int32_t *off = a.offsets().data<int32_t>(), *col = a.columns().data<int32_t>();
  Tensor gv, gx;
  dispatch_floating(g.dtype(), name, [&](auto zero) {
    using T = decltype(zero);
    const T *pg = g.data<T>(), *pv = values.data<T>(), *px = x.data<T>();
    if (need[0]) {  // d values[e, h] = <g[row e, head h], x[col e, head h]>
      gv = Tensor::empty(values.shape(), g.dtype());
      T* o = gv.data<T>();
      parallel_for(N, row_grain(E, N, F), [&](int64_t i0, int64_t i1) {
        for (int64_t i = i0; i < i1; ++i) {
          const T* gi = pg + i * F;
          for (int32_t e = off[i]; e < off[i + 1]; ++e) {
            const T* src = px + static_cast<int64_t>(col[e]) * F;
            for (int64_t h = 0; h < H; ++h) {
              T s = T(0);
              for (int64_t c = h * C; c < (h + 1) * C; ++c) s += gi[c] * src[c];
              o[e * H + h] = s;
            }
          }
        }
      });
    }
    if (need[1]) {  // d x = A^T g, row j of it from the entries of column j
      gx = Tensor::empty(x.shape(), g.dtype());
      T* o = gx.data<T>();
      const int32_t *toff = a.transpose_offsets().data<int32_t>(), *tent = a.transpose_entries().data<int32_t>(),
                    *row = a.rows().data<int32_t>();
      parallel_for(N, row_grain(E, N, F), [&](int64_t j0, int64_t j1) {
        for (int64_t j = j0; j < j1; ++j)
          for (int64_t h = 0; h < H; ++h)
            weighted_row_sum(
                o + j * F, h * C, (h + 1) * C, toff[j], toff[j + 1],
                [&](int64_t p) { return pg + static_cast<int64_t>(row[tent[p]]) * F; },
                [&](int64_t p) { return pv[tent[p] * H + h]; });
      });
    }
  });
  return {gv, gx};
}

}  // namespace ops

namespace graph {

Tensor spmm(const CsrGraph& a, const Tensor& x) {
  GEOGRAD_CHECK_SHAPE(x.defined(), "spmm: x is undefined");
  const Tensor& v = a.values();
  return spmm(a, v.defined() ? v : Tensor::ones(Shape{a.num_edges()}, x.dtype()), x);
}

}  // namespace graph
}  // namespace geograd
