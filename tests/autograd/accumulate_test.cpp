// The engine takes over a gradient buffer that nothing else holds instead of
// copying it; these cases would go wrong if it took one that is shared (the same
// gradient passed to two inputs, a gradient that is a saved or caller-held tensor).
#include <gtest/gtest.h>

#include <cmath>

#include "geograd/autograd/node.h"
#include "geograd/tensor/allocator.h"
#include "geograd/ops/ops.h"

#include "autograd/leaf.h"

using namespace geograd;
using geograd::testing::leaf;

namespace {

void expect_all(const Tensor& t, double value) {
  ASSERT_TRUE(t.defined());
  for (double v : t.to_vector<double>()) EXPECT_DOUBLE_EQ(v, value);
}
}  // namespace

TEST(Accumulate, SameTensorTwiceIntoOneOp) {
  // add's backward returns its incoming gradient for both inputs.
  Tensor x = leaf({1.0, 2.0, 3.0}, {3});
  sum(x + x).backward();
  expect_all(x.grad(), 2.0);
}

TEST(Accumulate, PassThroughGradientReachingTwoNodes) {
  // s = p + q, t = s + p, p = 2x, q = 5x: add hands one buffer to s and p, then
  // s's add hands its buffer to p (again) and q. dt/dx = 2 * 2 + 5 = 9; a slot
  // aliasing another would see the other's additions (q would get 2, giving 14).
  Tensor x = leaf({1.0, -1.0}, {2});
  const Tensor p = x * 2.0, q = x * 5.0;
  const Tensor s = p + q;
  sum(s + p).backward();
  expect_all(x.grad(), 9.0);
}

TEST(Accumulate, ReshapeViewOfTheIncomingGradient) {
  // reshape's backward returns a view sharing the incoming gradient's buffer.
  Tensor x = leaf({1.0, 2.0, 3.0, 4.0}, {2, 2});
  const Tensor r = reshape(x, {4});
  sum(r + r * 3.0).backward();
  expect_all(x.grad(), 4.0);
}

TEST(Accumulate, CallerSeedIsNotTakenOver) {
  // add passes the seed straight through to x; the second backward adds into
  // x.grad in place, which must not write into the caller's seed.
  Tensor x = leaf({1.0, 2.0}, {2});
  const Tensor c = Tensor::from_vector<double>({5.0, 5.0}, {2});
  const Tensor seed = Tensor::from_vector<double>({1.0, 1.0}, {2});
  (x + c).backward(seed);
  (x + c).backward(seed);
  expect_all(x.grad(), 2.0);
  expect_all(seed, 1.0);
}

TEST(Accumulate, LeafBackwardWithCallerSeed) {
  Tensor x = leaf({1.0, 2.0}, {2});
  const Tensor seed = Tensor::from_vector<double>({3.0, 3.0}, {2});
  x.backward(seed);
  x.backward(seed);
  expect_all(x.grad(), 6.0);
  expect_all(seed, 3.0);
}

namespace {
// A hand-made node whose backward returns a tensor it keeps (as an op that saved
// a constant gradient would). Built directly, not through record(): test-only.
struct ReturnsSaved {
  static constexpr const char* name = "returns_saved";
  Tensor saved;
  std::vector<Tensor> backward(const Tensor&, Needs) { return {saved}; }
};
}  // namespace

TEST(Accumulate, GradientThatIsASavedTensor) {
  Tensor x = leaf({1.0, 2.0}, {2});
  const Tensor constant = Tensor::from_vector<double>({10.0, 10.0}, {2});
  Tensor y = Tensor::zeros({2}, DType::F64);
  auto node = std::make_shared<OpNode<ReturnsSaved>>(ReturnsSaved{constant});
  node->inputs = {x.impl()};
  node->out_shape = y.shape();
  y.impl()->grad_fn = node;
  y.impl()->requires_grad = true;
  y.backward(Tensor::ones({2}, DType::F64));  // x.grad starts as `constant`'s values
  sum(x * 1.0).backward();                    // then 1 is added in place
  expect_all(x.grad(), 11.0);
  expect_all(constant, 10.0);
}

TEST(Accumulate, LeafGradientOwnsItsBufferAcrossSteps) {
  Tensor w = leaf({1.0, 2.0}, {2});
  sum(w * 3.0).backward();
  const Tensor first = w.grad();
  sum(w * 3.0).backward();
  expect_all(w.grad(), 6.0);  // accumulated in place into the first step's buffer
  EXPECT_EQ(first.raw_data(), w.grad().raw_data());
}

TEST(Accumulate, UnsharedGradientsAreNotCopied) {
  // Each y * 2.0 node's backward makes one new tensor; taking it over instead of
  // copying it means ten more nodes cost exactly ten more allocations.
  auto allocations_in_backward = [](int chain) {
    Tensor x = leaf({1.0, 2.0, 3.0}, {3});
    Tensor y = x;
    for (int i = 0; i < chain; ++i) y = y * 2.0;
    const Tensor loss = sum(y);
    const AllocatorStats before = allocator_stats();
    loss.backward();
    const AllocatorStats after = allocator_stats();
    EXPECT_DOUBLE_EQ(x.grad().data<double>()[0], std::pow(2.0, chain));
    return (after.system_allocs + after.cache_hits) - (before.system_allocs + before.cache_hits);
  };
  EXPECT_EQ(allocations_in_backward(11) - allocations_in_backward(1), 10);
}
