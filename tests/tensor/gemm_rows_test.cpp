// kernels::gemm_rows and kernels::gemm_outer_sum against a naive double product:
// every row-tile height (1..6 and beyond), column counts that fill whole panels,
// part of a panel, and part of a vector; several segments with null rows (all of
// a tile's rows null or only some); beta 0 / 1, with and without bias; packing
// from a plain and a transposed source; float and double.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "geograd/core/random.h"
#include "geograd/tensor/gemm_rows.h"

using namespace geograd;

namespace {

template <class T>
std::vector<T> random_values(size_t n, uint64_t seed) {
  Rng rng(seed);
  std::vector<T> v(n);
  for (auto& x : v) x = static_cast<T>(rng.uniform() * 2 - 1);
  return v;
}

template <class T>
double tolerance() {
  return std::is_same_v<T, float> ? 1e-5 : 1e-13;
}

// Segment s of row r in src, or null: in segment 1 every third row (tiles with
// some null rows), in segment 2 every other 6-row tile (tiles of null rows only).
template <class T>
const T* row_ptr(const std::vector<T>& src, int64_t r, int64_t s, int64_t S, int64_t L) {
  if (s == 1 && r % 3 == 0) return nullptr;
  if (s == 2 && (r / 6) % 2 == 1) return nullptr;
  return src.data() + (r * S + s) * L;
}

template <class T>
void check_rows(int64_t rows, int64_t S, int64_t L, int64_t N, bool transposed, T beta, bool with_bias) {
  SCOPED_TRACE(testing::Message() << "rows " << rows << " S " << S << " L " << L << " N " << N << " transposed "
                                  << transposed << " beta " << beta << " bias " << with_bias);
  const int64_t K = S * L, ld_src = (transposed ? K : N) + 2, ldc = N + 3;
  const auto src = random_values<T>(static_cast<size_t>((transposed ? N : K) * ld_src), 1);
  const auto a_data = random_values<T>(static_cast<size_t>(rows * K), 2);
  const auto bias = random_values<T>(static_cast<size_t>(N), 3);
  auto c = random_values<T>(static_cast<size_t>(rows * ldc), 4);
  const auto c0 = c;
  std::vector<const T*> a(static_cast<size_t>(rows * S));
  for (int64_t r = 0; r < rows; ++r)
    for (int64_t s = 0; s < S; ++s) a[r * S + s] = row_ptr(a_data, r, s, S, L);
  const auto packed = kernels::pack_b(src.data(), ld_src, transposed, K, N);
  kernels::gemm_rows<T>(rows, S, L, a.data(), packed, beta, with_bias ? bias.data() : nullptr, c.data(), ldc);
  for (int64_t r = 0; r < rows; ++r) {
    for (int64_t j = 0; j < N; ++j) {
      double want = (beta != T(0) ? double(c0[r * ldc + j]) : 0.0) + (with_bias ? double(bias[j]) : 0.0), mag = 1;
      for (int64_t s = 0; s < S; ++s) {
        if (!a[r * S + s]) continue;
        for (int64_t l = 0; l < L; ++l) {
          const int64_t kk = s * L + l;
          const double b = transposed ? src[j * ld_src + kk] : src[kk * ld_src + j];
          want += double(a[r * S + s][l]) * b;
          mag += std::abs(double(a[r * S + s][l]) * b);
        }
      }
      ASSERT_NEAR(c[r * ldc + j], want, tolerance<T>() * mag) << "row " << r << " column " << j;
    }
    for (int64_t j = N; j < ldc; ++j) ASSERT_EQ(c[r * ldc + j], c0[r * ldc + j]) << "wrote past column " << N;
  }
}

template <class T>
void check_outer(int64_t count, int64_t P, int64_t S, int64_t Q) {
  SCOPED_TRACE(testing::Message() << "count " << count << " P " << P << " S " << S << " Q " << Q);
  const int64_t lda = P + 1, ldc = S * Q + 2;
  const auto a = random_values<T>(static_cast<size_t>(count * lda), 5);
  const auto b_data = random_values<T>(static_cast<size_t>(count * S * Q), 6);
  auto c = random_values<T>(static_cast<size_t>(P * ldc), 7);
  const auto c0 = c;
  std::vector<const T*> b(static_cast<size_t>(count * S));
  for (int64_t t = 0; t < count; ++t)
    for (int64_t s = 0; s < S; ++s) b[t * S + s] = (t + s) % 4 == 3 ? nullptr : b_data.data() + (t * S + s) * Q;
  kernels::gemm_outer_sum<T>(count, P, S, Q, a.data(), lda, b.data(), c.data(), ldc);
  for (int64_t p = 0; p < P; ++p) {
    for (int64_t s = 0; s < S; ++s)
      for (int64_t q = 0; q < Q; ++q) {
        double want = c0[p * ldc + s * Q + q], mag = 1;
        for (int64_t t = 0; t < count; ++t)
          if (const T* bt = b[t * S + s]) {
            want += double(a[t * lda + p]) * bt[q];
            mag += std::abs(double(a[t * lda + p]) * bt[q]);
          }
        ASSERT_NEAR(c[p * ldc + s * Q + q], want, tolerance<T>() * mag) << "row " << p << " column " << s * Q + q;
      }
    for (int64_t j = S * Q; j < ldc; ++j) ASSERT_EQ(c[p * ldc + j], c0[p * ldc + j]) << "wrote past the columns";
  }
}

template <class T>
void all_rows_cases() {
  for (int64_t rows : {1, 5, 6, 7, 13, 30})
    for (int64_t N : {1, 15, 16, 64, 70, 150})
      for (auto [S, L] : {std::pair<int64_t, int64_t>{1, 9}, {3, 7}, {5, 16}}) {
        check_rows<T>(rows, S, L, N, false, T(0), false);
        check_rows<T>(rows, S, L, N, true, T(1), true);
      }
  check_rows<T>(12, 3, 4, 40, true, T(0), true);
  check_rows<T>(12, 3, 4, 40, false, T(1), false);
}

template <class T>
void all_outer_cases() {
  for (int64_t count : {1, 7, 40, 1500})  // 1500: more than one pass over the terms
    for (int64_t P : {1, 6, 11})
      for (auto [S, Q] : {std::pair<int64_t, int64_t>{1, 3}, {2, 16}, {3, 70}, {1, 128}}) check_outer<T>(count, P, S, Q);
}

TEST(GemmRows, FloatMatchesNaiveProduct) { all_rows_cases<float>(); }
TEST(GemmRows, DoubleMatchesNaiveProduct) { all_rows_cases<double>(); }
TEST(GemmOuterSum, FloatMatchesNaiveProduct) { all_outer_cases<float>(); }
TEST(GemmOuterSum, DoubleMatchesNaiveProduct) { all_outer_cases<double>(); }

TEST(GemmRows, AllRowsNullGivesBiasOnly) {
  const std::vector<float> w(4 * 20, 1.f), bias{1, 2, 3, 4};
  const auto packed = kernels::pack_b(w.data(), 20, true, 20, 4);
  std::vector<const float*> a(7 * 2, nullptr);
  std::vector<float> c(7 * 4, -9.f);
  kernels::gemm_rows<float>(7, 2, 10, a.data(), packed, 0.f, bias.data(), c.data(), 4);
  for (int64_t r = 0; r < 7; ++r)
    for (int64_t j = 0; j < 4; ++j) EXPECT_EQ(c[r * 4 + j], bias[j]);
}

}  // namespace
