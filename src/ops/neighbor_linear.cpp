#include "geograd/ops/neighbor_linear.h"

#include <algorithm>
#include <cstring>

#include "geograd/core/parallel.h"
#include "geograd/tensor/kernels.h"
#include "index_util.h"

namespace geograd::ops {

namespace {
// Rows per block: a block of `width` columns takes about 512 KiB (inside L2 with
// the packed GEMM panels; large enough that the per-call packing of the weight
// and the dW partial's read-modify-write stay small), between 32 and 1024 rows.
int64_t block_rows(int64_t width, size_t esize) {
  return std::clamp<int64_t>((int64_t{512} << 10) / std::max<int64_t>(1, width * static_cast<int64_t>(esize)), 32, 1024);
}

// A per-thread buffer that only grows: no allocation per block or per call.
template <class T>
T* scratch(size_t n) {
  thread_local std::vector<T> buf;
  if (buf.size() < n) buf.resize(n);
  return buf.data();
}

std::string str(const Tensor& t) { return t.defined() ? t.shape().str() : "undefined"; }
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
  detail::check_indices(neighbours, N, "gather_linear (nbr: rows of x " + input.shape().str() + ")", true);
  x = input, nbr = neighbours, w = weight;

  Tensor out = Tensor::empty(Shape{M, Cout}, x.dtype());
  dispatch_floating(x.dtype(), name, [&](auto zero) {
    using T = decltype(zero);
    const T *px = x.data<T>(), *pw = w.data<T>(), *pb = has_bias ? bias.data<T>() : nullptr;
    const int32_t* pn = nbr.data<int32_t>();
    T* po = out.data<T>();
    const int64_t R = block_rows(KC, sizeof(T)), blocks = (M + R - 1) / R;
    parallel_for(blocks, 1, [&](int64_t b0, int64_t b1) {
      T* buf = scratch<T>(static_cast<size_t>(R * KC));
      for (int64_t blk = b0; blk < b1; ++blk) {
        const int64_t m0 = blk * R, rows = std::min(M, m0 + R) - m0;
        for (int64_t r = 0; r < rows; ++r)
          for (int64_t k = 0; k < K; ++k) {
            const int32_t src = pn[(m0 + r) * K + k];
            T* dst = buf + r * KC + k * C;
            if (src < 0) std::fill(dst, dst + C, T(0));
            else std::copy(px + src * C, px + (src + 1) * C, dst);
          }
        T beta = T(0);
        if (pb) {
          for (int64_t r = 0; r < rows; ++r) std::copy(pb, pb + Cout, po + (m0 + r) * Cout);
          beta = T(1);
        }
        kernels::gemm<T>(false, true, rows, Cout, KC, T(1), buf, KC, pw, KC, beta, po + m0 * Cout, Cout);
      }
    });
  });
  return out;
}

std::vector<Tensor> GatherLinear::backward(const Tensor& g, Needs need) {
  const int64_t N = x.size(0), C = x.size(1), M = nbr.size(0), K = nbr.size(1), KC = K * C, Cout = w.size(0);
  const int64_t KO = K * Cout;
  Tensor gx, gw, gb;
  if (has_bias && need[3]) gb = kernels::sum_to(g, Shape{Cout});
  if (!need[0] && !need[2]) return {gx, Tensor(), gw, gb};

  // Entry (m, k) reads row n = nbr[m, k] through weight slice k: its bucket is
  // key n * K + k (-1 for a -1 neighbour). Entries are numbered e = k * M + m, so
  // within a bucket ascending e is ascending m, and m = e - k * M needs no division.
  // Serial: a parallel region costs more than this loop when a core is busy elsewhere.
  const int32_t* pn = nbr.data<int32_t>();
  std::vector<int64_t> keys(static_cast<size_t>(M * K));
  for (int64_t m = 0; m < M; ++m)
    for (int64_t k = 0; k < K; ++k) keys[k * M + m] = pn[m * K + k] < 0 ? -1 : int64_t{pn[m * K + k]} * K + k;
  dispatch_floating(x.dtype(), name, [&](auto zero) {
    using T = decltype(zero);
    const T *pg = g.data<T>(), *px = x.data<T>(), *pw = w.data<T>();
    // wr (K*Cout, C): row k*Cout + o is W_k's row o, so dX = G wr is one GEMM.
    Tensor wr;
    if (need[0]) {
      gx = Tensor::empty(x.shape(), x.dtype());
      wr = Tensor::empty(Shape{KO, C}, x.dtype());
      T* p = wr.data<T>();
      for (int64_t k = 0; k < K; ++k)
        for (int64_t o = 0; o < Cout; ++o) std::copy(pw + o * KC + k * C, pw + o * KC + (k + 1) * C, p + (k * Cout + o) * C);
    }
    const int64_t R = block_rows(KO, sizeof(T)), blocks = (N + R - 1) / R;
    const int64_t chunks = std::min<int64_t>(num_threads(), blocks);
    Tensor partial = need[2] ? Tensor::zeros(Shape{chunks, C, KO}, x.dtype()) : Tensor();
    parallel_for(chunks, 1, [&](int64_t c0, int64_t c1) {
      for (int64_t c = c0; c < c1; ++c) {
        const int64_t blk0 = blocks * c / chunks, blk1 = blocks * (c + 1) / chunks;
        // This chunk's buckets [lo, hi), built by the thread that uses them: bucket
        // key - lo lists the entries of key in ascending e (so ascending m).
        const int64_t lo = blk0 * R * K, hi = std::min(N, blk1 * R) * K;
        const auto rev = detail::ReverseIndex::build_keyed(M * K, hi - lo, [&](int64_t e) {
          return keys[e] >= lo && keys[e] < hi ? keys[e] - lo : int64_t{-1};
        });
        for (int64_t blk = blk0; blk < blk1; ++blk) {
          const int64_t n0 = blk * R, rows = std::min(N, n0 + R) - n0;
          if (rev.offsets[n0 * K - lo] == rev.offsets[(n0 + rows) * K - lo]) {  // no entry reads these rows
            if (need[0]) std::fill(gx.data<T>() + n0 * C, gx.data<T>() + (n0 + rows) * C, T(0));
            continue;
          }
          T* G = scratch<T>(static_cast<size_t>(R * KO));
          for (int64_t r = 0; r < rows; ++r)
            for (int64_t k = 0; k < K; ++k) {
              const int64_t key = (n0 + r) * K + k - lo;
              T* dst = G + (r * K + k) * Cout;
              const int64_t j0 = rev.offsets[key], j1 = rev.offsets[key + 1];
              if (j0 == j1) {
                std::fill(dst, dst + Cout, T(0));
                continue;
              }
              const int64_t first_e = k * M;  // entry e is row e - k * M of g
              const T* first = pg + (rev.positions[j0] - first_e) * Cout;
              std::copy(first, first + Cout, dst);
              for (int64_t j = j0 + 1; j < j1; ++j) {
                const T* src = pg + (rev.positions[j] - first_e) * Cout;
                for (int64_t o = 0; o < Cout; ++o) dst[o] += src[o];
              }
            }
          if (need[0])
            kernels::gemm<T>(false, false, rows, C, KO, T(1), G, KO, wr.data<T>(), C, T(0), gx.data<T>() + n0 * C, C);
          if (need[2])  // as (C, K*Cout) = X^T G: measured faster with Eigen than G^T X
            kernels::gemm<T>(true, false, C, KO, rows, T(1), px + n0 * C, C, G, KO, T(1),
                             partial.data<T>() + c * C * KO, KO);
        }
      }
    });
    if (need[2]) {  // sum the partials in chunk order, then back to (Cout, K*C)
      gw = Tensor::zeros(w.shape(), w.dtype());
      T* pgw = gw.data<T>();
      const T* pp = partial.data<T>();
      for (int64_t c = 0; c < chunks; ++c)
        for (int64_t i = 0; i < C; ++i) {
          const T* src = pp + (c * C + i) * KO;  // src[k * Cout + o] is dW[o, k * C + i]
          for (int64_t k = 0; k < K; ++k)
            for (int64_t o = 0; o < Cout; ++o) pgw[o * KC + k * C + i] += src[k * Cout + o];
        }
    }
  });
  return {gx, Tensor(), gw, gb};
}

}  // namespace geograd::ops
