#pragma once
// The AMX half of gemm_bf16: compiled alone with -mamx-tile -mamx-bf16 -mavx512bf16
// (gemm_bf16_amx.cpp), so call these only after bf16_gemm_available() said yes.
#include <cstdint>

namespace geograd::amx {

// Tile-state permission for this process (arch_prctl); true when granted.
bool request_tile_permission();

// gemm_bf16 for m, n, k >= 1; argument checks are the caller's. packed_b: op(B)
// as pack_b_whole laid it out (then b, ldb and trans_b are not read), or null.
void gemm(bool trans_a, bool trans_b, int64_t m, int64_t n, int64_t k, float alpha, const float* a, int64_t lda,
          const float* b, int64_t ldb, float beta, float* c, int64_t ldc, const uint16_t* packed_b = nullptr);

// op(B) (k x n) in the panels gemm packs it into, all of them: packed_b_elems(k, n)
// bf16 values at a 64-byte aligned dst.
int64_t packed_b_elems(int64_t k, int64_t n);
void pack_b_whole(bool trans_b, const float* b, int64_t ldb, int64_t k, int64_t n, uint16_t* dst);

void round_to_bf16(const float* x, uint16_t* y, int64_t n);

// Defined in gemm_bf16.cpp, which may use the C++ library: throws geograd::Error.
[[noreturn]] void out_of_memory(int64_t bytes);

}  // namespace geograd::amx
