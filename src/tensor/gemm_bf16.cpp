// gemm_bf16's portable half: the precision switch, CPU detection and argument
// checks. Compiled with the library's normal flags; the AMX code is in
// gemm_bf16_amx.cpp and runs only once detection succeeded.
#include "geograd/tensor/gemm_bf16.h"

#ifndef GEOGRAD_NO_AMX
#include <cpuid.h>
#endif

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <string>

#include "gemm_bf16_amx.h"
#include "geograd/core/error.h"

namespace geograd {
namespace {

// Multiply-adds from which the AMX kernel beats Eigen's float32 GEMM despite packing
// (one thread, C = A B^T: 16^3 0.85x, 32^3 2.4x, 48^3 1.6x, 64^3 2.8x as fast).
constexpr double kMinBf16Work = 1 << 15;

MatmulPrecision precision_from_env() {
  const char* env = std::getenv("GEOGRAD_MATMUL_PRECISION");
  if (env == nullptr || std::strcmp(env, "fp32") == 0) return MatmulPrecision::fp32;
  GEOGRAD_CHECK(std::strcmp(env, "bf16") == 0, "GEOGRAD_MATMUL_PRECISION must be bf16 or fp32, got '", env, "'");
  return MatmulPrecision::bf16;
}

// -1 until set, or read from the environment on first use (a bad value then
// throws from every matmul_precision() call until set_matmul_precision).
std::atomic<int> precision_state{-1};

#ifndef GEOGRAD_NO_AMX
// XCR0: which register states the OS saves (bits 5-7 AVX-512, 17-18 AMX tiles).
uint64_t xcr0() {
  uint32_t lo = 0, hi = 0;
  __asm__ volatile("xgetbv" : "=a"(lo), "=d"(hi) : "c"(0));
  return (static_cast<uint64_t>(hi) << 32) | lo;
}

bool cpu_has_amx_bf16() {
  unsigned eax, ebx, ecx, edx;
  if (!__get_cpuid_count(1, 0, &eax, &ebx, &ecx, &edx) || !(ecx & (1u << 27))) return false;  // OSXSAVE
  if (!__get_cpuid_count(7, 0, &eax, &ebx, &ecx, &edx)) return false;
  const bool avx512 = (ebx & (1u << 16)) && (ebx & (1u << 30)) && (ebx & (1u << 31));  // F, BW, VL
  const bool amx = (edx & (1u << 22)) && (edx & (1u << 24));                           // AMX-BF16, AMX-TILE
  if (!avx512 || !amx || !__get_cpuid_count(7, 1, &eax, &ebx, &ecx, &edx)) return false;
  const bool avx512_bf16 = eax & (1u << 5);
  const uint64_t need = (7ull << 5) | (3ull << 17) | 6ull;  // AVX-512 and tile state, plus SSE/AVX
  return avx512_bf16 && (xcr0() & need) == need;
}
#endif

void check_available(const char* op) {
  GEOGRAD_CHECK(bf16_gemm_available(), op,
                ": this CPU (or kernel) offers no AMX-BF16; use matmul precision fp32 (check bf16_gemm_available())");
}

}  // namespace

void set_matmul_precision(MatmulPrecision p) { precision_state.store(static_cast<int>(p), std::memory_order_relaxed); }

MatmulPrecision matmul_precision() {
  int p = precision_state.load(std::memory_order_relaxed);
  if (p < 0) {
    int unset = -1;
    precision_state.compare_exchange_strong(unset, static_cast<int>(precision_from_env()));
    p = precision_state.load(std::memory_order_relaxed);
  }
  return static_cast<MatmulPrecision>(p);
}

bool bf16_gemm_available() {
#ifdef GEOGRAD_NO_AMX
  return false;  // built by a compiler without the AMX instruction sets
#else
  static const bool ok = cpu_has_amx_bf16() && amx::request_tile_permission();
  return ok;
#endif
}

bool use_bf16_gemm(int64_t m, int64_t n, int64_t k) {
  // Fewer than 16 rows, columns or k would leave most of each tile padding.
  return matmul_precision() == MatmulPrecision::bf16 && m >= 16 && n >= 16 && k >= 16 &&
         static_cast<double>(m) * n * k >= kMinBf16Work && bf16_gemm_available();
}

void gemm_bf16(bool trans_a, bool trans_b, int64_t m, int64_t n, int64_t k, float alpha, const float* a,
               int64_t lda, const float* b, int64_t ldb, float beta, float* c, int64_t ldc) {
  check_available("gemm_bf16");
  GEOGRAD_CHECK(m >= 0 && n >= 0 && k >= 0, "gemm_bf16: negative size m=", m, " n=", n, " k=", k);
  if (m == 0 || n == 0) return;
  GEOGRAD_CHECK(lda >= (trans_a ? m : k) && ldb >= (trans_b ? k : n) && ldc >= n,
                "gemm_bf16: a row stride is shorter than its row (lda=", lda, " ldb=", ldb, " ldc=", ldc,
                " for m=", m, " n=", n, " k=", k, ")");
  if (k == 0) {  // C = beta * C, without reading C when beta == 0
    for (int64_t i = 0; i < m; ++i)
      for (int64_t j = 0; j < n; ++j) c[i * ldc + j] = beta == 0.f ? 0.f : beta * c[i * ldc + j];
    return;
  }
#ifndef GEOGRAD_NO_AMX
  amx::gemm(trans_a, trans_b, m, n, k, alpha, a, lda, b, ldb, beta, c, ldc);
#endif
}

void Bf16PackedB::Free::operator()(uint16_t* p) const { std::free(p); }

Bf16PackedB::Bf16PackedB(bool trans_b, int64_t k, int64_t n, const float* b, int64_t ldb) : k_(k), n_(n) {
  check_available("Bf16PackedB");
  GEOGRAD_CHECK(k >= 1 && n >= 1 && ldb >= (trans_b ? k : n), "Bf16PackedB: bad shape k=", k, " n=", n, " ldb=", ldb);
#ifndef GEOGRAD_NO_AMX
  const int64_t bytes = (amx::packed_b_elems(k, n) * 2 + 63) / 64 * 64;
  tiles_.reset(static_cast<uint16_t*>(std::aligned_alloc(64, static_cast<size_t>(bytes))));
  if (!tiles_) amx::out_of_memory(bytes);
  amx::pack_b_whole(trans_b, b, ldb, k, n, tiles_.get());
#endif
}

void gemm_bf16(bool trans_a, int64_t m, float alpha, const float* a, int64_t lda, const Bf16PackedB& b, float beta,
               float* c, int64_t ldc) {
  GEOGRAD_CHECK(m >= 0 && lda >= (trans_a ? m : b.k()) && ldc >= b.n(), "gemm_bf16: bad shape m=", m, " lda=", lda,
                " ldc=", ldc, " for packed B ", b.k(), " x ", b.n());
  if (m == 0) return;
#ifndef GEOGRAD_NO_AMX
  amx::gemm(trans_a, false, m, b.n(), b.k(), alpha, a, lda, nullptr, 0, beta, c, ldc, b.tiles());
#endif
}

void round_to_bf16(const float* x, uint16_t* y, int64_t n) {
  check_available("round_to_bf16");
#ifndef GEOGRAD_NO_AMX
  if (n > 0) amx::round_to_bf16(x, y, n);
#endif
}

}  // namespace geograd

namespace geograd::amx {
void out_of_memory(int64_t bytes) {
  throw Error(detail::concat("gemm_bf16: cannot allocate ", bytes, " bytes for the packed panels"));
}
}  // namespace geograd::amx
