#include "geograd/ops/neighbor_linear.h"

#include <algorithm>
#include <cstring>

#include "geograd/core/parallel.h"
#include "geograd/ops/index_util.h"
#include "geograd/tensor/gemm_rows.h"
#include "geograd/tensor/kernels.h"

namespace geograd::ops {

namespace {
// Output rows per forward block and per input-gradient block: a multiple of the
// kernel's 6-row tile, small enough for the row pointers and sums to sit in L1.
constexpr int64_t kBlockRows = 120;
// Weight-gradient terms per partial sum. Fixed (not per thread), so the bits do
// not depend on the thread count; grows for huge inputs to bound the partials.
int64_t weight_chunk_rows(int64_t M) { return std::max<int64_t>(2048, (M + 63) / 64); }

// A per-thread buffer that only grows: no allocation per block or per call.
template <class T>
T* scratch(size_t n) {
  thread_local std::vector<T> buf;
  if (buf.size() < n) buf.resize(n);
  return buf.data();
}

std::string str(const Tensor& t) { return t.defined() ? t.shape().str() : "undefined"; }

// rows[e] = row nbr[e] of x (C wide), or null for -1, for the `count` entries of nbr.
template <class T>
void neighbour_rows(const int32_t* nbr, int64_t count, const T* x, int64_t C, const T** rows) {
  for (int64_t e = 0; e < count; ++e) rows[e] = nbr[e] < 0 ? nullptr : x + int64_t{nbr[e]} * C;
}

// dX[n] = sum_k G[n, k, :] W_k with G[n, k, :] the sum of g[m] over the entries
// nbr[m, k] == n (ascending m): a row of gemm_rows whose segment k points into g
// when one entry reads (n, k) -- the usual case -- or at a sum when several do.
template <class T>
Tensor input_gradient(const int32_t* pn, const T* pg, const T* pw, int64_t N, int64_t C, int64_t M, int64_t K,
                      int64_t Cout) {
  const int64_t KC = K * C;
  // wk: (K*Cout, C), row k*Cout + o is W_k's row o.
  std::vector<T> wk(static_cast<size_t>(K * Cout * C));
  for (int64_t k = 0; k < K; ++k)
    for (int64_t o = 0; o < Cout; ++o) std::copy(pw + o * KC + k * C, pw + o * KC + (k + 1) * C, &wk[(k * Cout + o) * C]);
  const auto wkb = kernels::pack_b(wk.data(), C, false, K * Cout, C);
  // Per (k, n), the entries m with nbr[m, k] == n as a list in ascending m:
  // head[k*N + n] is the first m (-1: none), next[k*M + m] the one after it.
  std::vector<int32_t> head(static_cast<size_t>(K * N), -1), next(static_cast<size_t>(K * M));
  parallel_for(K, 1, [&](int64_t k0, int64_t k1) {  // each k owns its lists: no sharing
    for (int64_t k = k0; k < k1; ++k)
      for (int64_t m = M - 1; m >= 0; --m)
        if (const int32_t n = pn[m * K + k]; n >= 0) {
          int32_t& h = head[k * N + n];
          next[k * M + m] = h;
          h = static_cast<int32_t>(m);
        }
  });
  Tensor gx = Tensor::empty(Shape{N, C}, dtype_of<T>::value);
  T* pgx = gx.data<T>();
  parallel_for((N + kBlockRows - 1) / kBlockRows, 1, [&](int64_t b0, int64_t b1) {
    const T** rows = scratch<const T*>(static_cast<size_t>(kBlockRows * K));
    T* sums = scratch<T>(static_cast<size_t>(kBlockRows * K * Cout));
    for (int64_t blk = b0; blk < b1; ++blk) {
      const int64_t n0 = blk * kBlockRows, n = std::min(N, n0 + kBlockRows) - n0;
      for (int64_t r = 0; r < n; ++r)
        for (int64_t k = 0; k < K; ++k) {
          const int64_t i = r * K + k;
          int32_t m = head[k * N + n0 + r];
          if (m < 0 || next[k * M + m] < 0) {  // none or one entry: no sum to form
            rows[i] = m < 0 ? nullptr : pg + int64_t{m} * Cout;
            continue;
          }
          T* sum = sums + i * Cout;
          std::copy(pg + int64_t{m} * Cout, pg + int64_t{m + 1} * Cout, sum);
          while ((m = next[k * M + m]) >= 0)
            for (int64_t o = 0; o < Cout; ++o) sum[o] += pg[int64_t{m} * Cout + o];
          rows[i] = sum;
        }
      kernels::gemm_rows<T>(n, K, Cout, rows, wkb, T(0), nullptr, pgx + n0 * C, C);
    }
  });
  return gx;
}

// dW[:, k*C : (k+1)*C] = sum_m g[m]^T x[nbr[m, k]]: gemm_outer_sum over fixed
// chunks of m, the per-chunk partials summed in chunk order.
template <class T>
Tensor weight_gradient(const int32_t* pn, const T* pg, const T* px, int64_t C, int64_t M, int64_t K, int64_t Cout) {
  const int64_t KC = K * C, rows_per = weight_chunk_rows(M), chunks = std::max<int64_t>(1, (M + rows_per - 1) / rows_per);
  Tensor partial = Tensor::zeros(Shape{chunks, Cout, KC}, dtype_of<T>::value);
  parallel_for(chunks, 1, [&](int64_t c0, int64_t c1) {
    const T** rows = scratch<const T*>(static_cast<size_t>(rows_per * K));
    for (int64_t c = c0; c < c1; ++c) {
      const int64_t m0 = c * rows_per, n = std::min(M, m0 + rows_per) - m0;
      neighbour_rows(pn + m0 * K, n * K, px, C, rows);
      kernels::gemm_outer_sum<T>(n, Cout, K, C, pg + m0 * Cout, Cout, rows, partial.data<T>() + c * Cout * KC, KC);
    }
  });
  if (chunks == 1) return partial.view_as_shape({Cout, KC});
  Tensor gw = Tensor::zeros(Shape{Cout, KC}, dtype_of<T>::value);
  T* pgw = gw.data<T>();
  const T* pp = partial.data<T>();
  for (int64_t c = 0; c < chunks; ++c)
    for (int64_t i = 0; i < Cout * KC; ++i) pgw[i] += pp[c * Cout * KC + i];
  return gw;
}
}  // namespace

Tensor GatherLinear::forward(const Tensor& input, const Tensor& neighbours, const Tensor& weight, const Tensor& bias) {
  GEOGRAD_CHECK_SHAPE(input.defined() && input.dim() == 2, "gather_linear: x must be (N, C), got ", str(input));
  GEOGRAD_CHECK_SHAPE(neighbours.defined() && neighbours.dim() == 2, "gather_linear: nbr must be (M, K), got ",
                      str(neighbours));
  const int64_t N = input.size(0), C = input.size(1), M = neighbours.size(0), K = neighbours.size(1), KC = K * C;
  GEOGRAD_CHECK_SHAPE(weight.defined() && weight.dim() == 2 && weight.size(1) == KC, "gather_linear: weight ",
                      str(weight), " must be (Cout, K*C = ", KC, ") for x ", input.shape().str(), " and nbr ",
                      neighbours.shape().str());
  GEOGRAD_CHECK_SHAPE(weight.dtype() == input.dtype(), "gather_linear: x is ", dtype_name(input.dtype()),
                      ", weight is ", dtype_name(weight.dtype()));
  const int64_t Cout = weight.size(0);
  has_bias = bias.defined();
  GEOGRAD_CHECK_SHAPE(!has_bias || (bias.dim() == 1 && bias.size(0) == Cout && bias.dtype() == input.dtype()),
                      "gather_linear: bias ", str(bias), " must be (", Cout, ") ", dtype_name(input.dtype()));
  GEOGRAD_CHECK_SHAPE(N * K < (int64_t{1} << 31) && M * K < (int64_t{1} << 31), "gather_linear: ", M, " x ", K,
                      " neighbours of ", N, " rows: too many for the backward's int32 reverse lists");
  detail::check_indices(neighbours, N, "gather_linear (nbr: rows of x " + input.shape().str() + ")", true);
  x = input, nbr = neighbours, w = weight;

  Tensor out = Tensor::empty(Shape{M, Cout}, x.dtype());
  dispatch_floating(x.dtype(), name, [&](auto zero) {
    using T = decltype(zero);
    const T *px = x.data<T>(), *pb = has_bias ? bias.data<T>() : nullptr;
    const int32_t* pn = nbr.data<int32_t>();
    T* po = out.data<T>();
    const auto wt = kernels::pack_b(w.data<T>(), KC, true, KC, Cout);  // W^T, (K*C, Cout)
    const int64_t blocks = (M + kBlockRows - 1) / kBlockRows;
    parallel_for(blocks, 1, [&](int64_t b0, int64_t b1) {
      const T** rows = scratch<const T*>(static_cast<size_t>(kBlockRows * K));
      for (int64_t blk = b0; blk < b1; ++blk) {
        const int64_t m0 = blk * kBlockRows, n = std::min(M, m0 + kBlockRows) - m0;
        neighbour_rows(pn + m0 * K, n * K, px, C, rows);
        kernels::gemm_rows<T>(n, K, C, rows, wt, T(0), pb, po + m0 * Cout, Cout);
      }
    });
  });
  return out;
}

std::vector<Tensor> GatherLinear::backward(const Tensor& g, Needs need) {
  const int64_t N = x.size(0), C = x.size(1), M = nbr.size(0), K = nbr.size(1), Cout = w.size(0);
  Tensor gx, gw, gb;
  if (has_bias && need[3]) gb = kernels::sum_to(g, Shape{Cout});
  const int32_t* pn = nbr.data<int32_t>();
  dispatch_floating(x.dtype(), name, [&](auto zero) {
    using T = decltype(zero);
    const T *pg = g.data<T>(), *px = x.data<T>(), *pw = w.data<T>();
    if (need[0]) gx = input_gradient<T>(pn, pg, pw, N, C, M, K, Cout);
    if (need[2]) gw = weight_gradient<T>(pn, pg, px, C, M, K, Cout);
  });
  return {gx, Tensor(), gw, gb};
}

}  // namespace geograd::ops
