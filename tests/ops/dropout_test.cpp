// dropout: thread-count independent masks, eval identity, keep rate and scale.
#include <gtest/gtest.h>

#include <cstring>

#include "geograd/core/parallel.h"
#include "geograd/core/random.h"
#include "geograd/ops/dropout.h"

using namespace geograd;

namespace {
Tensor dropped(const Tensor& x, int threads, uint64_t seed) {
  const int saved = num_threads();
  set_num_threads(threads);
  manual_seed(seed);
  Tensor y = dropout(x, 0.3, true);
  set_num_threads(saved);
  return y;
}
}  // namespace

TEST(Dropout, MaskIsTheSameForOneAndTwoThreads) {
  const Tensor x = Tensor::ones({300, 700});  // several parallel chunks
  const Tensor a = dropped(x, 1, 5), b = dropped(x, 2, 5);
  EXPECT_EQ(std::memcmp(a.raw_data(), b.raw_data(), a.nbytes()), 0);
  const Tensor c = dropped(x, 2, 6);
  EXPECT_NE(std::memcmp(a.raw_data(), c.raw_data(), a.nbytes()), 0) << "a new seed must give a new mask";
}

TEST(Dropout, KeepsAboutOneMinusPAndScales) {
  manual_seed(1);
  const Tensor x = Tensor::full({200000}, 2.0, DType::F64);
  const Tensor y = dropout(x, 0.3, true);
  int64_t kept = 0;
  for (double v : y.to_vector<double>()) {
    if (v != 0) {
      ++kept;
      EXPECT_DOUBLE_EQ(v, 2.0 / 0.7);
    }
  }
  EXPECT_NEAR(static_cast<double>(kept) / 200000, 0.7, 0.005);  // ~5 standard deviations
}

TEST(Dropout, GradientUsesTheSameMask) {
  manual_seed(2);
  Tensor x = Tensor::uniform({50, 4}, 1, 2, DType::F64).set_requires_grad();
  Tensor y = dropout(x, 0.5, true);
  y.backward(Tensor::ones({50, 4}, DType::F64));
  const auto yv = y.to_vector<double>(), xv = x.to_vector<double>(), gv = x.grad().to_vector<double>();
  for (size_t i = 0; i < yv.size(); ++i) EXPECT_DOUBLE_EQ(gv[i] * xv[i], yv[i]);
}

TEST(Dropout, EvalAndZeroProbabilityAreIdentity) {
  const Tensor x = Tensor::ones({3, 4});
  EXPECT_EQ(dropout(x, 0.5, false).impl(), x.impl());
  EXPECT_EQ(dropout(x, 0.0, true).impl(), x.impl());
  const std::vector<float> all_dropped = dropout(x, 1.0, true).to_vector<float>();
  EXPECT_EQ(all_dropped, std::vector<float>(12, 0.0f));
  EXPECT_THROW(dropout(x, 1.5, true), ShapeError);
}
