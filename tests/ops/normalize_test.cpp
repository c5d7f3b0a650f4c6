// Normalisation layers: values against torch and against reference formulas
// built from reduce ops, running statistics, determinism and errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "geograd/core/parallel.h"
#include "geograd/core/random.h"
#include "geograd/ops/ops.h"

using namespace geograd;

namespace {
Tensor reals(const std::vector<double>& v, const Shape& s) { return Tensor::from_vector(v, s); }

void expect_near(const Tensor& a, const Tensor& b, double tol) {
  ASSERT_EQ(a.shape(), b.shape());
  const auto av = a.to(DType::F64).to_vector<double>(), bv = b.to(DType::F64).to_vector<double>();
  for (size_t i = 0; i < av.size(); ++i) ASSERT_NEAR(av[i], bv[i], tol) << "element " << i;
}

// (x - mean) / sqrt(biased var + eps) over `dims`, from reduce ops.
Tensor reference(const Tensor& x, const std::vector<int>& dims, double eps) {
  return (x - mean(x, dims, true)) / sqrt(var(x, dims, true, false) + eps);
}
}  // namespace

TEST(BatchNorm, TrainingMatchesTorchAndUpdatesRunningStats) {
  // Values printed by torch.nn.functional.batch_norm(training=True, momentum=0.1, eps=1e-5).
  const Tensor x = reals({1, 2, 3, -1, 0.5, 0}, {3, 2});
  Tensor rm = reals({0.1, -0.2}, {2}), rv = reals({1, 2}, {2});
  const Tensor y = batch_norm(x, rm, rv, reals({1.5, 0.5}, {2}), reals({0.1, -0.1}, {2}), true);
  expect_near(y, reals({-0.5943620989982232, 0.568150957156436, 2.18308629699467, -0.6345207657251488,
                        -1.2887241979964466, -0.2336301914312872}, {3, 2}), 1e-12);
  // By hand: batch means (1.5, 1/3), unbiased variances (1.75, 7/3).
  expect_near(rm, reals({0.9 * 0.1 + 0.1 * 1.5, 0.9 * -0.2 + 0.1 / 3}, {2}), 1e-15);
  expect_near(rv, reals({0.9 * 1 + 0.1 * 1.75, 0.9 * 2 + 0.1 * 7.0 / 3}, {2}), 1e-15);
}

TEST(BatchNorm, EvalUsesRunningStats) {
  const Tensor x = reals({1, 2, 3, -1}, {1, 2, 2});
  Tensor rm = reals({0.5, -1}, {2}), rv = reals({4, 0.25}, {2});
  const Tensor y = batch_norm(x, rm, rv, reals({2, 1}, {2}), reals({0, 1}, {2}), false, 0.1, 0.0);
  expect_near(y, reals({2 * 0.5 / 2, 1 + 3 / 0.5, 2 * 2.5 / 2, 1 + 0 / 0.5}, {1, 2, 2}), 1e-15);
  EXPECT_EQ(rm.to_vector<double>(), (std::vector<double>{0.5, -1})) << "eval must not touch running stats";
}

TEST(BatchNorm, ChannelsLastStatisticsOverAllButTheLastDim) {
  manual_seed(4);
  const Tensor x = Tensor::normal({3, 5, 4}, 2, 3, DType::F64);
  expect_near(batch_norm(x, Tensor(), Tensor(), Tensor(), Tensor(), true), reference(x, {0, 1}, 1e-5), 1e-12);
}

TEST(GroupInstanceLayerNorm, MatchReferenceFormulas) {
  manual_seed(5);
  const Tensor x = Tensor::normal({2, 5, 6}, 1, 2, DType::F64);
  const Tensor w = Tensor::normal({6}, 1, 0.5, DType::F64), b = Tensor::normal({6}, 0, 0.5, DType::F64);
  // group_norm, 3 groups of 2 channels: view (B, N, G, C/G), statistics over N and C/G.
  const Tensor g4 = reshape(x, {2, 5, 3, 2});
  expect_near(group_norm(x, 3, w, b), reshape(reference(g4, {1, 3}, 1e-5), {2, 5, 6}) * w + b, 1e-12);
  expect_near(instance_norm(x), reference(x, {1}, 1e-5), 1e-12);
  expect_near(layer_norm(x, w, b, 1e-3), reference(x, {2}, 1e-3) * w + b, 1e-12);
  expect_near(layer_norm(x, Tensor(), Tensor()), reference(x, {-1}, 1e-5), 1e-12);
}

TEST(Standardize, Float32IsAccurateAndThreadCountIndependent) {
  manual_seed(6);
  // A large common offset: a one-pass E[x^2] - E[x]^2 would lose the variance.
  const Tensor x = Tensor::normal({20000, 3, 8}, 1000, 1, DType::F32);
  const int saved = num_threads();
  set_num_threads(1);
  const Tensor a = batch_norm(x, Tensor(), Tensor(), Tensor(), Tensor(), true);
  const Tensor l1 = layer_norm(x, Tensor(), Tensor());
  set_num_threads(2);
  const Tensor b = batch_norm(x, Tensor(), Tensor(), Tensor(), Tensor(), true);
  const Tensor l2 = layer_norm(x, Tensor(), Tensor());
  set_num_threads(saved);
  EXPECT_EQ(std::memcmp(a.raw_data(), b.raw_data(), a.nbytes()), 0);
  EXPECT_EQ(std::memcmp(l1.raw_data(), l2.raw_data(), l1.nbytes()), 0);
  const Tensor x64 = x.to(DType::F64);
  expect_near(a, reference(x64, {0, 1}, 1e-5), 2e-3);
}

TEST(Normalize, ClearErrors) {
  const Tensor x = Tensor::zeros({2, 3, 4});
  EXPECT_THROW(group_norm(x, 3, Tensor(), Tensor()), ShapeError);
  EXPECT_THROW(batch_norm(Tensor::zeros({1, 4}), Tensor(), Tensor(), Tensor(), Tensor(), true), ShapeError);
  EXPECT_THROW(batch_norm(x, Tensor::zeros({3}), Tensor::ones({3}), Tensor(), Tensor(), true), ShapeError);
  EXPECT_THROW(layer_norm(x, Tensor::ones({3}), Tensor()), ShapeError);
  EXPECT_THROW(instance_norm(Tensor::zeros({4, 4})), ShapeError);
  EXPECT_THROW(standardize(x, {1, 2, 3, 5}, 1e-5), ShapeError);
}
