#include "geograd/tensor/gemm_rows.h"

#include <algorithm>
#include <cstring>

// Vectors are passed by value only between inlined functions of this file, so
// the ABI note GCC gives for builds without AVX-512 (GEOGRAD_PORTABLE) is moot.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace geograd::kernels {

namespace {

// One 64-byte SIMD vector (an AVX-512 register; two or four narrower ones on
// other targets). GCC and Clang vector extensions: the compiler picks the
// instructions for -march, and this file is built with -ffp-contract=fast so
// acc += a * b becomes one fused multiply-add.
template <class T>
struct Simd;
template <>
struct Simd<float> {
  typedef float V __attribute__((vector_size(64)));
};
template <>
struct Simd<double> {
  typedef double V __attribute__((vector_size(64)));
};
template <class T>
using Vec = typename Simd<T>::V;
template <class T>
constexpr int kLanes = 64 / sizeof(T);
constexpr int kMaxRows = 6;     // register tile: 6 rows x 4 vectors = 24 accumulators,
constexpr int kPanelVecs = 4;   // + 4 for B + 1 broadcast, inside AVX-512's 32 registers
constexpr int64_t kL1Bytes = 32 << 10;  // of B, read by all row tiles of a pass

template <class T>
inline __attribute__((always_inline)) Vec<T> load(const T* p) {
  Vec<T> v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
template <class T>
inline __attribute__((always_inline)) void store(T* p, const Vec<T>& v) {
  std::memcpy(p, &v, sizeof v);
}

template <class T>
constexpr int64_t panel_cols() {
  return int64_t{kPanelVecs} * kLanes<T>;
}

// Columns [col, col + width) of a panel: full vectors go straight to C, the
// partial last one through a small buffer. beta is 0 or 1.
template <class T, int NV>
inline __attribute__((always_inline)) void store_row(const Vec<T> (&acc)[NV], T* c, int64_t width, T beta,
                                                     const T* bias) {
  constexpr int W = kLanes<T>;
  for (int v = 0; v < NV; ++v) {
    const int64_t col = int64_t{v} * W;
    if (col + W <= width) {
      Vec<T> out = acc[v];
      if (beta != T(0)) out += load(c + col);
      if (bias) out += load(bias + col);
      store(c + col, out);
    } else {
      alignas(64) T tmp[W];
      store(tmp, acc[v]);
      for (int64_t j = 0; col + j < width; ++j)
        c[col + j] = (beta != T(0) ? c[col + j] : T(0)) + tmp[j] + (bias ? bias[col + j] : T(0));
      return;
    }
  }
}

// MR rows x one panel of NV vectors: c[r, :width] = beta c + bias + sum over
// segments s in [s0, s1) of a_r,s B_s.
template <class T, int MR, int NV>
void rows_tile(int64_t S, int64_t s0, int64_t s1, int64_t L, const T* const* a, const T* zeros, const T* panel,
               int64_t ld, T* c, int64_t ldc, int64_t width, T beta, const T* bias) {
  constexpr int W = kLanes<T>;
  Vec<T> acc[MR][NV] = {};
  for (int64_t s = s0; s < s1; ++s) {
    const T* ar[MR];
    for (int r = 0; r < MR; ++r) ar[r] = a[r * S + s] ? a[r * S + s] : zeros;
    const T* bs = panel + s * L * ld;
    for (int64_t l = 0; l < L; ++l) {
      Vec<T> bv[NV];
      for (int v = 0; v < NV; ++v) bv[v] = load(bs + l * ld + v * W);
      for (int r = 0; r < MR; ++r) {
        const T ai = ar[r][l];
        for (int v = 0; v < NV; ++v) acc[r][v] += ai * bv[v];
      }
    }
  }
  for (int r = 0; r < MR; ++r) store_row<T, NV>(acc[r], c + r * ldc, width, beta, bias);
}

#define GEOGRAD_ROWS_TILE_ARGS S, s0, s1, L, a, zeros, panel, ld, c, ldc, width, beta, bias
template <class T, int MR>
void rows_tile_nv(int nv, int64_t S, int64_t s0, int64_t s1, int64_t L, const T* const* a, const T* zeros,
                  const T* panel, int64_t ld, T* c, int64_t ldc, int64_t width, T beta, const T* bias) {
  switch (nv) {
    case 1: return rows_tile<T, MR, 1>(GEOGRAD_ROWS_TILE_ARGS);
    case 2: return rows_tile<T, MR, 2>(GEOGRAD_ROWS_TILE_ARGS);
    case 3: return rows_tile<T, MR, 3>(GEOGRAD_ROWS_TILE_ARGS);
    default: return rows_tile<T, MR, 4>(GEOGRAD_ROWS_TILE_ARGS);
  }
}

template <class T>
void rows_tile_any(int mr, int nv, int64_t S, int64_t s0, int64_t s1, int64_t L, const T* const* a, const T* zeros,
                   const T* panel, int64_t ld, T* c, int64_t ldc, int64_t width, T beta, const T* bias) {
  switch (mr) {
    case 1: return rows_tile_nv<T, 1>(nv, GEOGRAD_ROWS_TILE_ARGS);
    case 2: return rows_tile_nv<T, 2>(nv, GEOGRAD_ROWS_TILE_ARGS);
    case 3: return rows_tile_nv<T, 3>(nv, GEOGRAD_ROWS_TILE_ARGS);
    case 4: return rows_tile_nv<T, 4>(nv, GEOGRAD_ROWS_TILE_ARGS);
    case 5: return rows_tile_nv<T, 5>(nv, GEOGRAD_ROWS_TILE_ARGS);
    default: return rows_tile_nv<T, 6>(nv, GEOGRAD_ROWS_TILE_ARGS);
  }
}
#undef GEOGRAD_ROWS_TILE_ARGS

// MR rows of A (P side) x NV vectors of one segment's columns, over terms
// [t0, t1): c[r, :] += sum_t A[t, r] b[t*S + s][:].
template <class T, int MR, int NV>
void outer_tile(int64_t t0, int64_t t1, int64_t S, int64_t s, const T* a, int64_t lda, const T* const* b, int64_t q0,
                T* c, int64_t ldc) {
  constexpr int W = kLanes<T>;
  Vec<T> acc[MR][NV];
  for (int r = 0; r < MR; ++r)
    for (int v = 0; v < NV; ++v) acc[r][v] = load(c + r * ldc + v * W);
  for (int64_t t = t0; t < t1; ++t) {
    const T* bt = b[t * S + s];
    if (!bt) continue;
    Vec<T> bv[NV];
    for (int v = 0; v < NV; ++v) bv[v] = load(bt + q0 + v * W);
    const T* at = a + t * lda;
    for (int r = 0; r < MR; ++r) {
      const T ai = at[r];
      for (int v = 0; v < NV; ++v) acc[r][v] += ai * bv[v];
    }
  }
  for (int r = 0; r < MR; ++r)
    for (int v = 0; v < NV; ++v) store(c + r * ldc + v * W, acc[r][v]);
}

template <class T, int MR>
void outer_tile_nv(int nv, int64_t t0, int64_t t1, int64_t S, int64_t s, const T* a, int64_t lda, const T* const* b,
                   int64_t q0, T* c, int64_t ldc) {
  switch (nv) {
    case 1: return outer_tile<T, MR, 1>(t0, t1, S, s, a, lda, b, q0, c, ldc);
    case 2: return outer_tile<T, MR, 2>(t0, t1, S, s, a, lda, b, q0, c, ldc);
    case 3: return outer_tile<T, MR, 3>(t0, t1, S, s, a, lda, b, q0, c, ldc);
    default: return outer_tile<T, MR, 4>(t0, t1, S, s, a, lda, b, q0, c, ldc);
  }
}

template <class T>
void outer_tile_any(int mr, int nv, int64_t t0, int64_t t1, int64_t S, int64_t s, const T* a, int64_t lda,
                    const T* const* b, int64_t q0, T* c, int64_t ldc) {
  switch (mr) {
    case 1: return outer_tile_nv<T, 1>(nv, t0, t1, S, s, a, lda, b, q0, c, ldc);
    case 2: return outer_tile_nv<T, 2>(nv, t0, t1, S, s, a, lda, b, q0, c, ldc);
    case 3: return outer_tile_nv<T, 3>(nv, t0, t1, S, s, a, lda, b, q0, c, ldc);
    case 4: return outer_tile_nv<T, 4>(nv, t0, t1, S, s, a, lda, b, q0, c, ldc);
    case 5: return outer_tile_nv<T, 5>(nv, t0, t1, S, s, a, lda, b, q0, c, ldc);
    default: return outer_tile_nv<T, 6>(nv, t0, t1, S, s, a, lda, b, q0, c, ldc);
  }
}

}  // namespace

template <class T>
PackedB<T> pack_b(const T* src, int64_t ld, bool transposed, int64_t k, int64_t n) {
  constexpr int64_t W = kLanes<T>, PW = panel_cols<T>();
  PackedB<T> b;
  b.k = k, b.n = n;
  b.data.assign(static_cast<size_t>(k * ((n + W - 1) / W * W)), T(0));
  for (int64_t p0 = 0; p0 < n; p0 += PW) {
    const int64_t width = std::min(PW, n - p0), pw = (width + W - 1) / W * W;
    T* panel = b.data.data() + p0 * k;
    for (int64_t l = 0; l < k; ++l)
      for (int64_t j = 0; j < width; ++j)
        panel[l * pw + j] = transposed ? src[(p0 + j) * ld + l] : src[l * ld + p0 + j];
  }
  return b;
}

template <class T>
void gemm_rows(int64_t rows, int64_t S, int64_t L, const T* const* a, const PackedB<T>& b, T beta, const T* bias,
               T* c, int64_t ldc) {
  constexpr int64_t W = kLanes<T>, PW = panel_cols<T>();
  thread_local std::vector<T> zeros;  // what a null row pointer reads
  if (zeros.size() < static_cast<size_t>(L)) zeros.assign(static_cast<size_t>(L), T(0));
  // Segments per pass: one pass's slice of a panel (L rows each) stays in L1
  // while every row tile reads it; later passes add to what the first wrote.
  const int64_t per_pass = std::max<int64_t>(1, kL1Bytes / std::max<int64_t>(1, L * PW * int64_t{sizeof(T)}));
  for (int64_t s0 = 0; s0 < S; s0 += per_pass) {
    const int64_t s1 = std::min(S, s0 + per_pass);
    const T pass_beta = s0 == 0 ? beta : T(1);
    const T* pass_bias = s0 == 0 ? bias : nullptr;
    for (int64_t r0 = 0; r0 < rows; r0 += kMaxRows) {
      const int mr = static_cast<int>(std::min<int64_t>(kMaxRows, rows - r0));
      for (int64_t p0 = 0; p0 < b.n; p0 += PW) {
        const int64_t width = std::min(PW, b.n - p0), pw = (width + W - 1) / W * W;
        rows_tile_any<T>(mr, static_cast<int>(pw / W), S, s0, s1, L, a + r0 * S, zeros.data(),
                         b.data.data() + p0 * b.k, pw, c + r0 * ldc + p0, ldc, width, pass_beta,
                         pass_bias ? pass_bias + p0 : nullptr);
      }
    }
  }
}

template <class T>
void gemm_outer_sum(int64_t count, int64_t P, int64_t S, int64_t Q, const T* a, int64_t lda, const T* const* b,
                    T* c, int64_t ldc) {
  constexpr int64_t W = kLanes<T>, PW = panel_cols<T>();
  const int64_t q_vec = Q / W * W;  // columns in whole vectors; the rest below
  // Terms per pass: one pass's rows of A and its slice of one panel of b stay in
  // L1 while the row tiles of C walk over them.
  const int64_t step = std::clamp<int64_t>(kL1Bytes / ((std::min(PW, Q) + P) * int64_t{sizeof(T)}), 16, 1024);
  for (int64_t t0 = 0; t0 < count; t0 += step) {
    const int64_t t1 = std::min(count, t0 + step);
    for (int64_t s = 0; s < S; ++s) {
      for (int64_t q0 = 0; q0 < q_vec; q0 += PW)
        for (int64_t p0 = 0; p0 < P; p0 += kMaxRows)
          outer_tile_any<T>(static_cast<int>(std::min<int64_t>(kMaxRows, P - p0)),
                            static_cast<int>(std::min(PW, q_vec - q0) / W), t0, t1, S, s, a + p0, lda, b, q0,
                            c + p0 * ldc + s * Q + q0, ldc);
      for (int64_t t = t0; t < t1 && q_vec < Q; ++t) {  // the columns past the last whole vector
        const T* bt = b[t * S + s];
        if (!bt) continue;
        for (int64_t p = 0; p < P; ++p)
          for (int64_t q = q_vec; q < Q; ++q) c[p * ldc + s * Q + q] += a[t * lda + p] * bt[q];
      }
    }
  }
}

#define GEOGRAD_GEMM_ROWS(T)                                                                                       \
  template PackedB<T> pack_b<T>(const T*, int64_t, bool, int64_t, int64_t);                                       \
  template void gemm_rows<T>(int64_t, int64_t, int64_t, const T* const*, const PackedB<T>&, T, const T*, T*,       \
                             int64_t);                                                                             \
  template void gemm_outer_sum<T>(int64_t, int64_t, int64_t, int64_t, const T*, int64_t, const T* const*, T*,      \
                                  int64_t);
GEOGRAD_GEMM_ROWS(float)
GEOGRAD_GEMM_ROWS(double)
#undef GEOGRAD_GEMM_ROWS

}  // namespace geograd::kernels
