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

TEST(FusedNorm, Float32IsAccurateAndThreadCountIndependent) {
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

TEST(FusedNorm, ClearErrors) {
  const Tensor x = Tensor::zeros({2, 3, 4});
  EXPECT_THROW(group_norm(x, 3, Tensor(), Tensor()), ShapeError);
  EXPECT_THROW(batch_norm(Tensor::zeros({1, 4}), Tensor(), Tensor(), Tensor(), Tensor(), true), ShapeError);
  EXPECT_THROW(batch_norm(x, Tensor::zeros({3}), Tensor::ones({3}), Tensor(), Tensor(), true), ShapeError);
  EXPECT_THROW(layer_norm(x, Tensor::ones({3}), Tensor()), ShapeError);
  EXPECT_THROW(instance_norm(Tensor::zeros({4, 4})), ShapeError);
  EXPECT_THROW(standardize(x, {1, 2, 3, 5}, 1e-5), ShapeError);
  EXPECT_THROW(instance_norm(x, Tensor(), Tensor(), 1e-5, NormFusion{Tensor::zeros({2, 3, 3}), true}), ShapeError);
  EXPECT_THROW(fused_norm(x, {2, 3, 4, 1}, Tensor::ones({3}), Tensor(), 1e-5), ShapeError);  // 3 does not divide 4
}

namespace {
struct FusedCase {
  Tensor x, w, b, r, seed;
};

// Values and gradients of instance norm + affine + residual + ReLU, fused or as
// the unfused chain of ops.
std::vector<Tensor> run_norm_chain(FusedCase& c, bool fused) {
  for (Tensor* t : {&c.x, &c.w, &c.b, &c.r}) t->zero_grad();
  const Tensor y = fused ? instance_norm(c.x, c.w, c.b, 1e-5, NormFusion{c.r, true})
                         : relu(standardize(c.x, {c.x.size(0), c.x.size(1), c.x.size(2), 1}, 1e-5) * c.w + c.b + c.r);
  y.backward(c.seed);
  return {y.detach(), c.x.grad(), c.w.grad(), c.b.grad(), c.r.grad()};
}
}  // namespace

TEST(FusedNorm, FusedEpilogueMatchesTheUnfusedChainAcrossBlocks) {
  manual_seed(7);
  // 700 rows of 48 channels per sample: several row blocks per statistic, the last one partial.
  FusedCase c{Tensor::normal({3, 700, 48}, 0.5, 2, DType::F32), Tensor::normal({48}, 1, 0.5, DType::F32),
              Tensor::normal({48}, 0, 0.5, DType::F32), Tensor::normal({3, 700, 48}, 0, 1, DType::F32),
              Tensor::normal({3, 700, 48}, 0, 1, DType::F32)};
  for (Tensor* t : {&c.x, &c.w, &c.b, &c.r}) t->set_requires_grad();
  const std::vector<Tensor> fused = run_norm_chain(c, true), chain = run_norm_chain(c, false);
  const char* what[] = {"y", "dx", "dweight", "dbias", "dresidual"};
  for (size_t i = 0; i < fused.size(); ++i) {
    SCOPED_TRACE(what[i]);
    // dweight / dbias sum 2100 rows: float32 rounding of the chain's own sums.
    expect_near(fused[i], chain[i], i == 2 || i == 3 ? 2e-3 : 2e-5);
  }
  const int saved = num_threads();
  set_num_threads(1);
  const std::vector<Tensor> one = run_norm_chain(c, true);
  set_num_threads(2);
  const std::vector<Tensor> two = run_norm_chain(c, true);
  set_num_threads(saved);
  for (size_t i = 0; i < one.size(); ++i)
    EXPECT_EQ(std::memcmp(one[i].raw_data(), two[i].raw_data(), one[i].nbytes()), 0) << what[i];
}

TEST(FusedNorm, InputReluMatchesReluThenNorm) {
  manual_seed(9);
  // Training and eval batch norm (statistics of relu(x), or the running ones).
  for (bool training : {true, false}) {
    Tensor x = Tensor::normal({3, 600, 40}, 0, 1, DType::F32).set_requires_grad();
    Tensor w = Tensor::normal({40}, 1, 0.3, DType::F32).set_requires_grad();
    const Tensor b = Tensor::normal({40}, 0, 0.3, DType::F32), seed = Tensor::normal({3, 600, 40}, 0, 1, DType::F32);
    Tensor rm = Tensor::normal({40}, 0.3, 0.1, DType::F32), rv = Tensor::uniform({40}, 0.5, 1.5, DType::F32);
    Tensor rm2 = rm.clone(), rv2 = rv.clone();
    const Tensor fused = batch_norm(x, rm, rv, w, b, training, 0.1, 1e-5, NormFusion{Tensor(), false, true});
    fused.backward(seed);
    const Tensor dx = x.grad(), dw = w.grad();
    x.zero_grad(), w.zero_grad();
    const Tensor chain = batch_norm(relu(x), rm2, rv2, w, b, training);
    chain.backward(seed);
    SCOPED_TRACE(training ? "training" : "eval");
    expect_near(fused, chain, 1e-5);
    expect_near(dx, x.grad(), 1e-5);
    expect_near(dw, w.grad(), 2e-3);  // sums over 1800 rows in float32
    expect_near(rm, rm2, 1e-6);
    expect_near(rv, rv2, 1e-6);
  }
}

TEST(FusedNorm, NoGradKeepsNothingAndGivesTheSameValues) {
  manual_seed(8);
  const Tensor x = Tensor::normal({2, 50, 8}, 0, 1, DType::F32), r = Tensor::normal({2, 50, 8}, 0, 1, DType::F32);
  const Tensor w = Tensor::normal({8}, 1, 0.5, DType::F32), b = Tensor::normal({8}, 0, 0.5, DType::F32);
  const Tensor with_grad = group_norm(x.clone().set_requires_grad(), 4, w, b, 1e-5, NormFusion{r, true});
  Tensor without;
  {
    NoGradGuard guard;
    without = group_norm(x, 4, w, b, 1e-5, NormFusion{r, true});
  }
  EXPECT_EQ(std::memcmp(with_grad.raw_data(), without.raw_data(), with_grad.nbytes()), 0);
}
