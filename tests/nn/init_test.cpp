#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "geograd/core/random.h"
#include "geograd/nn/init.h"
#include "geograd/nn/linear.h"

using namespace geograd;
using namespace geograd::nn;

namespace {
struct Stats {
  double mean, stddev, min, max;
  int64_t n;
};

Stats stats_of(const Tensor& t) {
  const std::vector<float> v = t.to_vector<float>();
  double s = 0, s2 = 0;
  for (float x : v) s += x;
  const double mean = s / v.size();
  for (float x : v) s2 += (x - mean) * (x - mean);
  return {mean, std::sqrt(s2 / v.size()), *std::min_element(v.begin(), v.end()),
          *std::max_element(v.begin(), v.end()), static_cast<int64_t>(v.size())};
}

// Mean within 5 standard errors of 0, sample std within 1% of the formula
// (the std's own standard error is about 0.1% at this size).
void expect_centred_with_std(const Stats& s, double expected_std) {
  EXPECT_NEAR(s.mean, 0.0, 5 * expected_std / std::sqrt(static_cast<double>(s.n)));
  EXPECT_NEAR(s.stddev / expected_std, 1.0, 0.01) << "std " << s.stddev << " vs " << expected_std;
}

void expect_uniform_bound(const Stats& s, double bound) {
  EXPECT_GE(s.min, -bound);
  EXPECT_LE(s.max, bound);
  EXPECT_GT(s.max, 0.999 * bound);
  EXPECT_LT(s.min, -0.999 * bound);
  expect_centred_with_std(s, bound / std::sqrt(3.0));
}

Tensor big(int64_t out = 256, int64_t in = 2048) { return Tensor::empty({out, in}); }
}  // namespace

TEST(Init, GainsMatchTorch) {
  EXPECT_DOUBLE_EQ(init::calculate_gain("linear"), 1.0);
  EXPECT_DOUBLE_EQ(init::calculate_gain("conv1d"), 1.0);
  EXPECT_DOUBLE_EQ(init::calculate_gain("sigmoid"), 1.0);
  EXPECT_DOUBLE_EQ(init::calculate_gain("tanh"), 5.0 / 3.0);
  EXPECT_DOUBLE_EQ(init::calculate_gain("relu"), std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(init::calculate_gain("leaky_relu", 0.2), std::sqrt(2.0 / 1.04));
  EXPECT_DOUBLE_EQ(init::calculate_gain("leaky_relu", std::sqrt(5.0)), std::sqrt(1.0 / 3.0));
  EXPECT_DOUBLE_EQ(init::calculate_gain("selu"), 0.75);
  EXPECT_THROW(init::calculate_gain("swish"), Error);
}

TEST(Init, FansFollowTorchLayout) {
  const init::Fans f2 = init::fans(Shape{64, 5});
  EXPECT_EQ(f2.in, 5);
  EXPECT_EQ(f2.out, 64);
  const init::Fans f3 = init::fans(Shape{16, 4, 3});  // (out, in, kernel)
  EXPECT_EQ(f3.in, 12);
  EXPECT_EQ(f3.out, 48);
  EXPECT_THROW(init::fans(Shape{7}), ShapeError);
}

TEST(Init, KaimingUniformRelu) {
  manual_seed(11);
  Tensor t = big();
  init::kaiming_uniform(t, 0.0, init::FanMode::FanIn, "relu");
  expect_uniform_bound(stats_of(t), std::sqrt(2.0) * std::sqrt(3.0 / 2048));
}

TEST(Init, KaimingUniformFanOutLeakyRelu) {
  manual_seed(12);
  Tensor t = big(2048, 256);
  init::kaiming_uniform(t, 0.2, init::FanMode::FanOut, "leaky_relu");
  expect_uniform_bound(stats_of(t), std::sqrt(2.0 / 1.04) * std::sqrt(3.0 / 2048));
}

TEST(Init, KaimingNormal) {
  manual_seed(13);
  Tensor t = big();
  init::kaiming_normal(t, 0.0, init::FanMode::FanIn, "relu");
  expect_centred_with_std(stats_of(t), std::sqrt(2.0) / std::sqrt(2048.0));
  Tensor u = big();
  init::kaiming_normal(u, 0.0, init::FanMode::FanOut, "relu");
  expect_centred_with_std(stats_of(u), std::sqrt(2.0) / std::sqrt(256.0));
}

TEST(Init, XavierUniformAndNormal) {
  manual_seed(14);
  Tensor t = big();
  init::xavier_uniform(t, 2.0);
  expect_uniform_bound(stats_of(t), 2.0 * std::sqrt(6.0 / (256 + 2048)));
  Tensor u = big();
  init::xavier_normal(u);
  expect_centred_with_std(stats_of(u), std::sqrt(2.0 / (256 + 2048)));
}

TEST(Init, NormalConstantZerosOnes) {
  manual_seed(15);
  Tensor t = big();
  init::normal(t, 0.0, 0.02);
  expect_centred_with_std(stats_of(t), 0.02);
  Tensor c = Tensor::empty({3, 2}, DType::F64);
  init::constant(c, 0.25);
  EXPECT_EQ(c.to_vector<double>(), std::vector<double>(6, 0.25));
  init::zeros(c);
  EXPECT_EQ(c.to_vector<double>(), std::vector<double>(6, 0.0));
  init::ones(c);
  EXPECT_EQ(c.to_vector<double>(), std::vector<double>(6, 1.0));
  Tensor ints = Tensor::zeros({2}, DType::I32);
  EXPECT_THROW(init::ones(ints), ShapeError);
}

TEST(Init, DrawsAreReproducibleFromTheSeed) {
  Tensor a = big(8, 8), b = big(8, 8);
  manual_seed(99);
  init::kaiming_uniform(a);
  manual_seed(99);
  init::kaiming_uniform(b);
  EXPECT_EQ(a.to_vector<float>(), b.to_vector<float>());
  init::kaiming_uniform(b);
  EXPECT_NE(a.to_vector<float>(), b.to_vector<float>());
}

TEST(Init, LinearDefaultIsTorchsKaimingUniformSqrt5) {
  manual_seed(16);
  Linear l(1024, 512);
  const double bound = 1.0 / std::sqrt(1024.0);
  expect_uniform_bound(stats_of(l.weight), bound);
  const Stats b = stats_of(l.bias);
  EXPECT_GE(b.min, -bound);
  EXPECT_LE(b.max, bound);
  EXPECT_GT(b.max - b.min, 1.8 * bound);  // 512 draws span nearly the whole interval
}
