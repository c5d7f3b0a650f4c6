#pragma once
// Opt-in bfloat16 matmul precision (like torch.set_float32_matmul_precision("medium")):
// float32 tensors in and out, op(A) and op(B) rounded to bfloat16 (round to nearest
// even), products accumulated in float32 on Intel AMX tiles.
//
// Trade-off: bfloat16 keeps 8 mantissa bits (about 3 decimal digits), so each input
// carries a relative rounding error of up to 2^-9; the accumulation itself is float32.
// Denormals (|x| < 1.18e-38) become signed zeros: in the rounding of the inputs and
// in the AMX dot product's result. Training with it is the usual mixed-precision
// trade; float64 GEMMs never change.
#include <cstdint>
#include <memory>

namespace geograd {

enum class MatmulPrecision { fp32, bf16 };

// Precision used by kernels::gemm<float>. The initial value comes from the
// environment, GEOGRAD_MATMUL_PRECISION=bf16|fp32 (default fp32). bf16 is a hint:
// on a CPU without AMX-BF16 the float32 GEMM runs.
void set_matmul_precision(MatmulPrecision p);
MatmulPrecision matmul_precision();

// True when the CPU has AMX-TILE, AMX-BF16 and AVX512-BF16 and the kernel granted
// this process the tile state. Checked once; thread-safe.
bool bf16_gemm_available();

// What kernels::gemm<float> asks before each serial product: precision is bf16, the
// kernel is available and the product is big enough to pay for packing.
bool use_bf16_gemm(int64_t m, int64_t n, int64_t k);

// Serial C = alpha * op(A) * op(B) + beta * C with the conventions of kernels::gemm
// (row-major; op(A) m x k, op(B) k x n; lda/ldb/ldc are row strides of the stored
// matrices). beta == 0 never reads C. Throws geograd::Error if !bf16_gemm_available().
void gemm_bf16(bool trans_a, bool trans_b, int64_t m, int64_t n, int64_t k, float alpha, const float* a,
               int64_t lda, const float* b, int64_t ldb, float beta, float* c, int64_t ldc);

// op(B) (k x n, the conventions of gemm_bf16) rounded to bfloat16 and laid out in
// tiles once, for several products with different A (a layer's weight, used by
// every block of rows): gemm_bf16 with it skips packing B. It copies B: later
// changes to b do not reach it. Throws geograd::Error if !bf16_gemm_available().
class Bf16PackedB {
 public:
  Bf16PackedB(bool trans_b, int64_t k, int64_t n, const float* b, int64_t ldb);
  int64_t k() const { return k_; }
  int64_t n() const { return n_; }
  const uint16_t* tiles() const { return tiles_.get(); }

 private:
  struct Free {
    void operator()(uint16_t* p) const;
  };
  int64_t k_, n_;
  std::unique_ptr<uint16_t, Free> tiles_;
};

// C = alpha * op(A) * B + beta * C with B packed beforehand (op(A) m x b.k()).
void gemm_bf16(bool trans_a, int64_t m, float alpha, const float* a, int64_t lda, const Bf16PackedB& b, float beta,
               float* c, int64_t ldc);

// y[i] = bfloat16 bits of x[i], rounded exactly as gemm_bf16 rounds its inputs.
// Throws geograd::Error if !bf16_gemm_available().
void round_to_bf16(const float* x, uint16_t* y, int64_t n);

}  // namespace geograd
