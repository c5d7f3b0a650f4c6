// gemm_bf16 (AMX) against a float64 reference computed from the bf16-rounded inputs,
// so the only error left is the float32 accumulation. Also: the fp32 -> bf16
// rounding, and the matmul-precision switch in kernels::gemm.
#include "geograd/tensor/gemm_bf16.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <utility>
#include <vector>

#include "geograd/core/error.h"
#include "geograd/core/parallel.h"
#include "geograd/core/random.h"
#include "geograd/tensor/kernels.h"

using namespace geograd;

namespace {

#define SKIP_WITHOUT_AMX() \
  if (!bf16_gemm_available()) GTEST_SKIP() << "no AMX-BF16 on this machine"

uint32_t bits(float x) {
  uint32_t u;
  std::memcpy(&u, &x, 4);
  return u;
}
float from_bits(uint32_t u) {
  float x;
  std::memcpy(&x, &u, 4);
  return x;
}

// Scalar round-to-nearest-even to bf16; NaN becomes a quiet NaN of the same sign.
uint16_t bf16_rne(float x) {
  const uint32_t u = bits(x);
  if ((u & 0x7fffffffu) > 0x7f800000u) return static_cast<uint16_t>((u >> 16) | 0x40u);
  return static_cast<uint16_t>((u + 0x7fffu + ((u >> 16) & 1u)) >> 16);
}
float bf16_value(uint16_t h) { return from_bits(static_cast<uint32_t>(h) << 16); }

uint16_t hw_round(float x) {
  uint16_t h;
  round_to_bf16(&x, &h, 1);
  return h;
}

// A stored rows x cols matrix with row stride ld; the padding holds a sentinel.
struct Stored {
  int64_t rows, cols, ld;
  std::vector<float> v;
  Stored(int64_t r, int64_t c, int64_t pad, Rng& rng) : rows(r), cols(c), ld(c + pad), v(r * (c + pad), 7.5f) {
    for (int64_t i = 0; i < r; ++i)
      for (int64_t j = 0; j < c; ++j) v[i * ld + j] = static_cast<float>(rng.uniform(-1, 1));
  }
  float at(int64_t i, int64_t j) const { return v[i * ld + j]; }
};

struct Case {
  bool ta, tb;
  int64_t m, n, k;
  float alpha = 1.f, beta = 0.f;
  int64_t pad = 0;  // extra row stride on A, B and C
};

// Runs gemm_bf16 on random inputs and checks every element of C, and that C's
// padding is untouched.
void check_case(const Case& cs, uint64_t seed) {
  Rng rng(seed);
  const Stored a(cs.ta ? cs.k : cs.m, cs.ta ? cs.m : cs.k, cs.pad, rng);
  const Stored b(cs.tb ? cs.n : cs.k, cs.tb ? cs.k : cs.n, cs.pad, rng);
  Stored c(cs.m, cs.n, cs.pad, rng);
  const std::vector<float> c0 = c.v;
  gemm_bf16(cs.ta, cs.tb, cs.m, cs.n, cs.k, cs.alpha, a.v.data(), a.ld, b.v.data(), b.ld, cs.beta, c.v.data(), c.ld);
  // Rounded op(A) (m x k) and op(B)^T (n x k), so the reference loop runs over rows.
  std::vector<double> ra(cs.m * cs.k), rb(cs.n * cs.k);
  for (int64_t i = 0; i < cs.m; ++i)
    for (int64_t p = 0; p < cs.k; ++p) ra[i * cs.k + p] = bf16_value(bf16_rne(cs.ta ? a.at(p, i) : a.at(i, p)));
  for (int64_t j = 0; j < cs.n; ++j)
    for (int64_t p = 0; p < cs.k; ++p) rb[j * cs.k + p] = bf16_value(bf16_rne(cs.tb ? b.at(j, p) : b.at(p, j)));
  int failures = 0;
  for (int64_t i = 0; i < cs.m && failures < 5; ++i) {
    for (int64_t j = 0; j < cs.n; ++j) {
      double s = 0, mag = 0;
      for (int64_t p = 0; p < cs.k; ++p) {
        const double x = ra[i * cs.k + p] * rb[j * cs.k + p];
        s += x;
        mag += std::abs(x);
      }
      const double c_in = c0[i * c.ld + j];
      const double ref = cs.alpha * s + (cs.beta == 0.f ? 0.0 : cs.beta * c_in);
      const double tol = 1e-5 * (std::abs(cs.alpha) * mag + std::abs(cs.beta * c_in)) + 1e-30;
      const double got = c.at(i, j);
      if (!(std::abs(got - ref) <= tol)) {
        ADD_FAILURE() << "ta=" << cs.ta << " tb=" << cs.tb << " m=" << cs.m << " n=" << cs.n << " k=" << cs.k
                      << " alpha=" << cs.alpha << " beta=" << cs.beta << " pad=" << cs.pad << ": C(" << i << ","
                      << j << ") = " << got << ", expected " << ref << " (tol " << tol << ")";
        if (++failures >= 5) break;
      }
    }
  }
  for (int64_t i = 0; i < cs.m; ++i)
    for (int64_t j = cs.n; j < c.ld; ++j) ASSERT_EQ(c.at(i, j), 7.5f) << "padding of C written at " << i << "," << j;
}

const int64_t kSizes[] = {1, 15, 17, 31, 33, 100, 257};

}  // namespace

TEST(Bf16Round, TiesToEvenAndSpecials) {
  SKIP_WITHOUT_AMX();
  // 1 + 2^-8 is halfway between 1 and 1 + 2^-7: the even neighbour (1) wins.
  EXPECT_EQ(hw_round(1.0f + 0x1p-8f), 0x3f80);
  // 1 + 3 * 2^-8 is halfway between 1 + 2^-7 (odd) and 1 + 2^-6 (even).
  EXPECT_EQ(hw_round(1.0f + 3 * 0x1p-8f), 0x3f82);
  EXPECT_EQ(hw_round(1.0f + 0x1p-8f + 0x1p-20f), 0x3f81);  // just above halfway: up
  EXPECT_EQ(hw_round(-1.0f - 0x1p-8f), 0xbf80);
  EXPECT_EQ(hw_round(-0.0f), 0x8000);
  EXPECT_EQ(hw_round(std::numeric_limits<float>::infinity()), 0x7f80);
  EXPECT_EQ(hw_round(std::numeric_limits<float>::max()), 0x7f80);  // rounds up to infinity
  // Denormal inputs are flushed to signed zero (AVX512-BF16 conversion); the
  // smallest normal survives.
  EXPECT_EQ(hw_round(1e-39f), 0x0000);
  EXPECT_EQ(hw_round(-3e-39f), 0x8000);
  EXPECT_EQ(hw_round(std::numeric_limits<float>::min()), 0x0080);
  for (uint32_t nan : {0x7fc00000u, 0x7f800001u, 0xffc12345u, 0x7fffffffu}) {
    const uint16_t h = hw_round(from_bits(nan));
    EXPECT_TRUE(std::isnan(bf16_value(h))) << std::hex << nan << " -> " << h;
    EXPECT_EQ(h >> 15, nan >> 31) << "sign of NaN " << std::hex << nan;
  }
}

TEST(Bf16Round, MatchesScalarRoundingOnManyNormalFloats) {
  SKIP_WITHOUT_AMX();
  Rng rng(3);
  std::vector<float> x(100003);
  for (size_t i = 0; i < x.size(); ++i) {
    // Random normal floats, every third one made an exact tie (low 16 bits 0x8000).
    uint32_t u = static_cast<uint32_t>(rng.next());
    u = (u & 0x807fffffu) | ((64 + static_cast<uint32_t>(rng.below(128))) << 23);
    if (i % 3 == 0) u = (u & 0xffff0000u) | 0x8000u;
    x[i] = from_bits(u);
  }
  std::vector<uint16_t> y(x.size());
  round_to_bf16(x.data(), y.data(), static_cast<int64_t>(x.size()));  // odd length: masked tail
  for (size_t i = 0; i < x.size(); ++i) ASSERT_EQ(y[i], bf16_rne(x[i])) << "x = " << x[i] << " at " << i;
}

TEST(GemmBf16, AllTransposesAndOddSizes) {
  SKIP_WITHOUT_AMX();
  uint64_t seed = 1;
  for (int t = 0; t < 4; ++t)
    for (int64_t m : kSizes)
      for (int64_t n : kSizes)
        for (int64_t k : kSizes) check_case({(t & 1) != 0, (t & 2) != 0, m, n, k}, seed++);
}

TEST(GemmBf16, AlphaBetaAndRowStrides) {
  SKIP_WITHOUT_AMX();
  const float ab[][2] = {{1, 1}, {-0.5f, 0}, {2, 0.5f}, {1, -1}, {0.25f, 1}};
  uint64_t seed = 100;
  for (int t = 0; t < 4; ++t)
    for (auto [alpha, beta] : ab)
      for (int64_t s : {17, 100})  // 100: two 32-wide blocks plus an edge
        for (int64_t pad : {0, 7}) check_case({(t & 1) != 0, (t & 2) != 0, s, s + 3, s - 1, alpha, beta, pad}, seed++);
}

TEST(GemmBf16, SeveralKBlocksAndPanels) {
  SKIP_WITHOUT_AMX();
  // k = 1000 and 1300 take several L1 sub-blocks, k = 2500 two L2 blocks (the later
  // ones accumulate into C); 600 x 1300 x 400 three row panels, two column panels.
  uint64_t seed = 200;
  for (int t = 0; t < 4; ++t) {
    const bool ta = (t & 1) != 0, tb = (t & 2) != 0;
    check_case({ta, tb, 40, 50, 1000}, seed++);
    check_case({ta, tb, 33, 65, 1300, 1.f, 1.f, 3}, seed++);
    check_case({ta, tb, 35, 48, 1000, 0.5f, 2.f}, seed++);
    check_case({ta, tb, 20, 40, 2500, 1.f, 0.f}, seed++);
    check_case({ta, tb, 17, 33, 2500, -2.f, 0.5f, 1}, seed++);
  }
  check_case({false, true, 600, 1300, 400, 1.f, 0.f, 0}, seed++);
  check_case({true, false, 600, 1300, 400, 1.f, 1.f, 5}, seed++);
}

TEST(GemmBf16, BetaZeroNeverReadsC) {
  SKIP_WITHOUT_AMX();
  Rng rng(5);
  for (float alpha : {1.f, 3.f}) {
    const Stored a(40, 70, 0, rng), b(70, 33, 0, rng);
    std::vector<float> c(40 * 33, std::numeric_limits<float>::quiet_NaN());
    gemm_bf16(false, false, 40, 33, 70, alpha, a.v.data(), 70, b.v.data(), 33, 0.f, c.data(), 33);
    for (float x : c) ASSERT_FALSE(std::isnan(x));
  }
}

TEST(GemmBf16, ZeroInnerDimensionScalesC) {
  SKIP_WITHOUT_AMX();
  std::vector<float> c = {1, 2, 3, 4}, c_nan(4, std::numeric_limits<float>::quiet_NaN());
  const float dummy = 0;
  gemm_bf16(false, false, 2, 2, 0, 1.f, &dummy, 1, &dummy, 2, 0.5f, c.data(), 2);
  EXPECT_EQ(c, (std::vector<float>{0.5f, 1, 1.5f, 2}));
  gemm_bf16(false, false, 2, 2, 0, 1.f, &dummy, 1, &dummy, 2, 0.f, c_nan.data(), 2);
  EXPECT_EQ(c_nan, std::vector<float>(4, 0.f));
}

TEST(GemmBf16, BitwiseRepeatable) {
  SKIP_WITHOUT_AMX();
  Rng rng(9);
  const Stored a(300, 700, 0, rng), b(129, 700, 0, rng), other(64, 64, 0, rng);
  std::vector<float> c1(300 * 129), c2(300 * 129), junk(64 * 64);
  gemm_bf16(false, true, 300, 129, 700, 1.f, a.v.data(), 700, b.v.data(), 700, 0.f, c1.data(), 129);
  // Another shape in between reuses (and refills) the thread's packing buffers.
  gemm_bf16(true, false, 64, 64, 64, 1.f, other.v.data(), 64, other.v.data(), 64, 0.f, junk.data(), 64);
  gemm_bf16(false, true, 300, 129, 700, 1.f, a.v.data(), 700, b.v.data(), 700, 0.f, c2.data(), 129);
  EXPECT_EQ(std::memcmp(c1.data(), c2.data(), c1.size() * sizeof(float)), 0);
}

TEST(GemmBf16, ShortRowStrideIsAnError) {
  SKIP_WITHOUT_AMX();
  std::vector<float> a(100), b(100), c(100);
  EXPECT_THROW(gemm_bf16(false, false, 4, 4, 8, 1.f, a.data(), 7, b.data(), 4, 0.f, c.data(), 4), Error);
  EXPECT_THROW(gemm_bf16(false, true, 4, 4, 8, 1.f, a.data(), 8, b.data(), 4, 0.f, c.data(), 4), Error);
}

namespace {

// Restores fp32 and the thread count when a test ends.
struct PrecisionScope {
  int threads = num_threads();
  ~PrecisionScope() {
    set_matmul_precision(MatmulPrecision::fp32);
    set_num_threads(threads);
  }
};

}  // namespace

TEST(MatmulPrecision, Bf16RoutesFloatGemmAndFp32DoesNot) {
  SKIP_WITHOUT_AMX();
  PrecisionScope scope;
  set_num_threads(1);
  const int64_t m = 70, n = 90, k = 300;
  Rng rng(11);
  const Stored a(m, k, 0, rng), b(n, k, 0, rng);
  std::vector<float> amx(m * n), routed(m * n), fp32(m * n);
  gemm_bf16(false, true, m, n, k, 1.f, a.v.data(), k, b.v.data(), k, 0.f, amx.data(), n);
  set_matmul_precision(MatmulPrecision::bf16);
  EXPECT_EQ(matmul_precision(), MatmulPrecision::bf16);
  kernels::gemm<float>(false, true, m, n, k, 1.f, a.v.data(), k, b.v.data(), k, 0.f, routed.data(), n);
  EXPECT_EQ(std::memcmp(amx.data(), routed.data(), amx.size() * sizeof(float)), 0);
  set_matmul_precision(MatmulPrecision::fp32);
  kernels::gemm<float>(false, true, m, n, k, 1.f, a.v.data(), k, b.v.data(), k, 0.f, fp32.data(), n);
  // fp32 keeps all 24 bits: its error against the exact product is far below bf16's.
  double err_fp32 = 0, err_bf16 = 0;
  for (int64_t i = 0; i < m; ++i)
    for (int64_t j = 0; j < n; ++j) {
      double exact = 0;
      for (int64_t p = 0; p < k; ++p) exact += static_cast<double>(a.at(i, p)) * b.at(j, p);
      err_fp32 = std::max(err_fp32, std::abs(fp32[i * n + j] - exact));
      err_bf16 = std::max(err_bf16, std::abs(amx[i * n + j] - exact));
    }
  EXPECT_LT(err_fp32, 1e-4);
  EXPECT_GT(err_bf16, 100 * err_fp32);
}

TEST(MatmulPrecision, Bf16SlabsOnTwoThreadsMatchTheSerialKernel) {
  SKIP_WITHOUT_AMX();
  PrecisionScope scope;
  set_matmul_precision(MatmulPrecision::bf16);
  set_num_threads(2);
  // Row slabs (m large) and column slabs (n large): alpha == 1 results do not depend
  // on the blocking, so they equal one serial call bitwise.
  for (auto [m, n] : {std::pair<int64_t, int64_t>{1000, 64}, {64, 1000}}) {
    const int64_t k = 200;
    Rng rng(12);
    const Stored a(k, m, 0, rng), b(k, n, 0, rng);
    std::vector<float> serial(m * n), split(m * n);
    gemm_bf16(true, false, m, n, k, 1.f, a.v.data(), m, b.v.data(), n, 0.f, serial.data(), n);
    kernels::gemm<float>(true, false, m, n, k, 1.f, a.v.data(), m, b.v.data(), n, 0.f, split.data(), n);
    EXPECT_EQ(std::memcmp(serial.data(), split.data(), serial.size() * sizeof(float)), 0) << m << " x " << n;
  }
}

TEST(MatmulPrecision, DoubleGemmNeverChanges) {
  PrecisionScope scope;
  Rng rng(13);
  const int64_t m = 64, n = 48, k = 200;
  std::vector<double> a(m * k), b(k * n), c_fp32(m * n), c_bf16(m * n);
  for (double& x : a) x = rng.uniform(-1, 1);
  for (double& x : b) x = rng.uniform(-1, 1);
  kernels::gemm<double>(false, false, m, n, k, 1.0, a.data(), k, b.data(), n, 0.0, c_fp32.data(), n);
  set_matmul_precision(MatmulPrecision::bf16);
  kernels::gemm<double>(false, false, m, n, k, 1.0, a.data(), k, b.data(), n, 0.0, c_bf16.data(), n);
  EXPECT_EQ(c_fp32, c_bf16);
  double exact = 0;
  for (int64_t p = 0; p < k; ++p) exact += a[p] * b[p * n];
  EXPECT_NEAR(c_bf16[0], exact, 1e-12);
}

TEST(MatmulPrecision, SmallProductsStayFp32) {
  PrecisionScope scope;
  set_matmul_precision(MatmulPrecision::bf16);
  EXPECT_FALSE(use_bf16_gemm(8, 512, 512));      // too few rows to fill a tile
  EXPECT_FALSE(use_bf16_gemm(16, 16, 16));       // too little work to pay for packing
  EXPECT_EQ(use_bf16_gemm(256, 256, 256), bf16_gemm_available());
  set_matmul_precision(MatmulPrecision::fp32);
  EXPECT_FALSE(use_bf16_gemm(256, 256, 256));
}

TEST(GemmBf16, PackedBGivesTheSameBitsAsPackingPerCall) {
  SKIP_WITHOUT_AMX();
  // Several column panels and k blocks (k = 2500), odd edges, both transposes of B
  // and of A, beta 0 and 1, and one packed B used by products of different m.
  uint64_t seed = 300;
  struct Shape3 {
    int64_t k, n;
  };
  for (const Shape3 kn : {Shape3{70, 33}, Shape3{1280, 256}, Shape3{2500, 40}, Shape3{300, 1300}})
    for (bool tb : {false, true}) {
      Rng rng(seed++);
      const Stored b(tb ? kn.n : kn.k, tb ? kn.k : kn.n, 3, rng);
      const Bf16PackedB packed(tb, kn.k, kn.n, b.v.data(), b.ld);
      for (int64_t m : {17, 100})
        for (bool ta : {false, true})
          for (float beta : {0.f, 1.f}) {
            const Stored a(ta ? kn.k : m, ta ? m : kn.k, 1, rng), c0(m, kn.n, 0, rng);
            std::vector<float> want = c0.v, got = c0.v;
            gemm_bf16(ta, tb, m, kn.n, kn.k, 1.f, a.v.data(), a.ld, b.v.data(), b.ld, beta, want.data(), kn.n);
            gemm_bf16(ta, m, 1.f, a.v.data(), a.ld, packed, beta, got.data(), kn.n);
            ASSERT_EQ(std::memcmp(want.data(), got.data(), want.size() * sizeof(float)), 0)
                << "k " << kn.k << " n " << kn.n << " m " << m << " ta " << ta << " tb " << tb << " beta " << beta;
          }
    }
}

TEST(MatmulPrecision, SharedBMatchesGemmInEitherPrecision) {
  PrecisionScope scope;
  set_num_threads(1);  // serial: gemm packs per call, SharedB once
  Rng rng(14);
  const int64_t k = 320, n = 64;
  const Stored b(n, k, 0, rng);  // op(B) = B^T, as MeshConv's weight
  for (MatmulPrecision p : {MatmulPrecision::fp32, MatmulPrecision::bf16}) {
    if (p == MatmulPrecision::bf16 && !bf16_gemm_available()) continue;
    set_matmul_precision(p);
    const kernels::SharedB<float> shared(true, k, n, b.v.data(), k, 100);
    for (int64_t m : {8, 100, 257}) {  // 8 rows: below the bf16 kernel's minimum, fp32 either way
      const Stored a(m, k, 0, rng);
      std::vector<float> want(m * n), got(m * n);
      kernels::gemm<float>(false, true, m, n, k, 1.f, a.v.data(), k, b.v.data(), k, 0.f, want.data(), n);
      shared.gemm(false, m, 1.f, a.v.data(), k, 0.f, got.data(), n);
      EXPECT_EQ(std::memcmp(want.data(), got.data(), want.size() * sizeof(float)), 0)
          << "m " << m << (p == MatmulPrecision::bf16 ? " bf16" : " fp32");
    }
  }
}
