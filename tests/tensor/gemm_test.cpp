// kernels::gemm against a naive double-precision product, on shapes that take
// each of its paths on two threads: serial, row slabs (m >= n), column slabs
// (n > m), and the split inner dimension (small C, long k); every transpose
// combination, strided operands, beta 0 / 1 / other. Also: repeated calls on the
// same thread count give the same bits.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "geograd/core/parallel.h"
#include "geograd/core/random.h"
#include "geograd/tensor/kernels.h"

using namespace geograd;

namespace {
struct Case {
  int64_t m, n, k;
};

std::vector<float> random_floats(size_t n, uint64_t seed) {
  Rng rng(seed);
  std::vector<float> v(n);
  for (auto& x : v) x = static_cast<float>(rng.uniform() * 2 - 1);
  return v;
}

class ThreadCount {
 public:
  explicit ThreadCount(int n) : saved_(num_threads()) { set_num_threads(n); }
  ~ThreadCount() { set_num_threads(saved_); }

 private:
  int saved_;
};

// Runs one case with row strides padded by 3 elements; returns the largest
// error relative to sum |a||b| per element.
double worst_error(const Case& cs, bool ta, bool tb, float alpha, float beta, std::vector<float>* out = nullptr) {
  const int64_t ar = ta ? cs.k : cs.m, ac = ta ? cs.m : cs.k;
  const int64_t br = tb ? cs.n : cs.k, bc = tb ? cs.k : cs.n;
  const int64_t lda = ac + 3, ldb = bc + 3, ldc = cs.n + 3;
  const auto a = random_floats(static_cast<size_t>(ar * lda), 1);
  const auto b = random_floats(static_cast<size_t>(br * ldb), 2);
  auto c = random_floats(static_cast<size_t>(cs.m * ldc), 3);
  const auto c0 = c;
  kernels::gemm<float>(ta, tb, cs.m, cs.n, cs.k, alpha, a.data(), lda, b.data(), ldb, beta, c.data(), ldc);
  double worst = 0;
  for (int64_t i = 0; i < cs.m; ++i)
    for (int64_t j = 0; j < cs.n; ++j) {
      double acc = 0, mag = 0;
      for (int64_t p = 0; p < cs.k; ++p) {
        const double x = ta ? a[p * lda + i] : a[i * lda + p];
        const double y = tb ? b[j * ldb + p] : b[p * ldb + j];
        acc += x * y;
        mag += std::abs(x * y);
      }
      const double want = alpha * acc + (beta == 0 ? 0.0 : beta * c0[i * ldc + j]);
      worst = std::max(worst, std::abs(c[i * ldc + j] - want) / (mag + 1));
    }
  if (out) *out = c;
  return worst;
}

const std::vector<Case> kCases = {
    {7, 5, 3},       // serial: below the parallel threshold
    {256, 64, 160},  // rows (m >= n)
    {48, 640, 96},   // columns (n > m)
    {20, 700, 200},  // columns: too few rows to split
    {600, 40, 120},  // rows: too few columns to split
    {12, 10, 30000}, // inner dimension
};
}  // namespace

TEST(Gemm, MatchesNaiveProductOnEverySplit) {
  for (int threads : {1, 2}) {
    const ThreadCount tc(threads);
    for (const Case& cs : kCases)
      for (int t = 0; t < 4; ++t)
        for (float beta : {0.0f, 1.0f, -0.5f}) {
          SCOPED_TRACE(::testing::Message() << threads << " threads, " << cs.m << "x" << cs.n << "x" << cs.k
                                            << " ta=" << (t & 1) << " tb=" << (t >> 1) << " beta=" << beta);
          EXPECT_LT(worst_error(cs, t & 1, t >> 1, 1.5f, beta), 1e-5);
        }
  }
}

TEST(Gemm, RepeatableBitsForAThreadCount) {
  const ThreadCount tc(2);
  for (const Case& cs : kCases) {
    std::vector<float> first, second;
    worst_error(cs, false, true, 1.0f, 0.0f, &first);
    worst_error(cs, false, true, 1.0f, 0.0f, &second);
    EXPECT_EQ(0, std::memcmp(first.data(), second.data(), first.size() * sizeof(float))) << cs.m << "x" << cs.n;
  }
}
