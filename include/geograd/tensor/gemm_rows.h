#pragma once
// Register-tiled GEMMs whose gathered side is given row by row through pointers,
// for the fused neighbour ops: gathered rows are read where they lie, never copied
// into a buffer or packed, and B is packed once per op call instead of once per
// block. On the narrow shapes of those ops (64-256 output columns, a few hundred
// rows per block) this beats Eigen, which packs both sides on every call.
//
//   gemm_rows:      C[r, :] = beta C[r, :] + bias + sum_s a[r*S + s] (1 x L) B_s,
//                   B_s = rows s*L .. s*L+L-1 of a packed K x N matrix, K = S*L
//   gemm_outer_sum: C[:, s*Q : s*Q+Q] += sum_t A[t, :]^T b[t*S + s]  (weight gradients)
//
// gemm_rows reads a null row pointer as a row of zeros (so 0 * inf is NaN, as in a
// dense product); gemm_outer_sum skips a term with a null pointer. Serial:
// callers split rows over threads, so the bits depend on their split only.
// Always in the element type: the bfloat16 matmul precision does not apply.
// Instantiated for float and double.
#include <cstdint>
#include <vector>

namespace geograd::kernels {

// A K x N matrix in column panels of four SIMD vectors (64 floats), the last one
// zero-padded to whole vectors: the layout gemm_rows streams.
template <class T>
struct PackedB {
  int64_t k = 0, n = 0;
  std::vector<T> data;
};

// B = src (K x N, row stride ld), or B = src^T when transposed (src N x K): a
// Linear weight (Cout, K) packs as the K x Cout right-hand side of x W^T.
template <class T>
PackedB<T> pack_b(const T* src, int64_t ld, bool transposed, int64_t k, int64_t n);

// rows x b.n output. a: rows * S pointers, each to L contiguous elements or null (zeros);
// S * L == b.k. beta is 0 (C is not read) or 1; bias: b.n elements or null.
template <class T>
void gemm_rows(int64_t rows, int64_t S, int64_t L, const T* const* a, const PackedB<T>& b, T beta, const T* bias,
               T* c, int64_t ldc);

// C is P x (S*Q), accumulated into. A: count x P dense (row stride lda);
// b: count * S pointers, each to Q contiguous elements or null (term skipped).
template <class T>
void gemm_outer_sum(int64_t count, int64_t P, int64_t S, int64_t Q, const T* a, int64_t lda, const T* const* b,
                    T* c, int64_t ldc);

}  // namespace geograd::kernels
