#include <gtest/gtest.h>

#include "geograd/autograd/gradcheck.h"
#include "autograd/leaf.h"
#include "geograd/ops/ops.h"

using namespace geograd;
using geograd::testing::leaf;

TEST(Engine, AccumulatesThroughSharedSubgraph) {
  // y = x*x + 3x uses x three times; dy/dx = 2x + 3
  Tensor x = leaf({1.0, -2.0}, {2});
  Tensor y = sum(x * x + x * 3.0);
  y.backward();
  EXPECT_DOUBLE_EQ(x.grad().data<double>()[0], 5.0);
  EXPECT_DOUBLE_EQ(x.grad().data<double>()[1], -1.0);
}

TEST(Engine, GradientsAccumulateAcrossBackwardCalls) {
  Tensor x = leaf({2.0}, {1});
  sum(x * x).backward();
  sum(x * x).backward();
  EXPECT_DOUBLE_EQ(x.grad().item(), 8.0);
  x.zero_grad();
  EXPECT_FALSE(x.grad().defined());
}

TEST(Engine, DeepChainDoesNotOverflowTheStack) {
  Tensor x = leaf({1.0}, {1});
  Tensor y = x;
  for (int i = 0; i < 200000; ++i) y = y * 1.0;
  sum(y).backward();
  EXPECT_DOUBLE_EQ(x.grad().item(), 1.0);
}

TEST(Engine, DroppingADeepGraphWithoutBackwardIsSafe) {
  Tensor x = leaf({1.0}, {1});
  {
    Tensor y = x;
    for (int i = 0; i < 500000; ++i) y = exp(y * 0.0);
  }  // the whole chain is destroyed here
  SUCCEED();
}

TEST(Engine, NonScalarNeedsSeed) {
  Tensor x = leaf({1.0, 2.0}, {2});
  Tensor y = x * 2.0;
  try {
    y.backward();
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("seed gradient"), std::string::npos) << e.what();
  }
  y.backward(Tensor::from_vector<double>({1.0, 1.0}, {2}));
  EXPECT_DOUBLE_EQ(x.grad().data<double>()[1], 2.0);
}

TEST(Engine, SecondBackwardThroughReleasedGraphFails) {
  Tensor x = leaf({1.0}, {1});
  Tensor y = sum(exp(x));
  y.backward();
  try {
    y.backward();
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("already released"), std::string::npos) << e.what();
  }
}

TEST(Engine, ShapeMismatchNamesOpAndShapes) {
  Tensor a = leaf({1, 2, 3, 4, 5, 6}, {2, 3});
  Tensor b = leaf({1, 2}, {2});
  try {
    add(a, b);
    FAIL() << "expected an error";
  } catch (const ShapeError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("add"), std::string::npos) << m;
    EXPECT_NE(m.find("(2, 3)"), std::string::npos) << m;
    EXPECT_NE(m.find("(2)"), std::string::npos) << m;
  }
}

TEST(Engine, NoGradGuardAllocatesNoNodes) {
  Tensor x = leaf({1.0, 2.0}, {2});
  const int64_t before = Node::total_created();
  {
    NoGradGuard guard;
    Tensor y = sum(relu(x * x) + exp(x));
    EXPECT_FALSE(y.requires_grad());
  }
  EXPECT_EQ(Node::total_created(), before);
  Tensor z = sum(x * x);
  EXPECT_GT(Node::total_created(), before);
}

TEST(Engine, DetachCutsTheGraph) {
  Tensor x = leaf({3.0}, {1});
  Tensor y = sum(x * x.detach());
  y.backward();
  EXPECT_DOUBLE_EQ(x.grad().item(), 3.0);
}

TEST(Engine, GraphIsFreedWhenOutputDies) {
  Tensor x = leaf({1.0}, {1});
  std::weak_ptr<Node> node;
  {
    Tensor y = exp(x);  // Exp saves its output: must not form a cycle
    node = y.impl()->grad_fn;
    EXPECT_FALSE(node.expired());
  }
  EXPECT_TRUE(node.expired());
}

TEST(Gradcheck, CatchesAWrongGradient) {
  // x * detach(x) has true derivative 2x but backward reports x: gradcheck must fail.
  Tensor x = leaf({0.5, -0.7, 1.1}, {3});
  const GradcheckResult r = gradcheck([](const std::vector<Tensor>& in) { return in[0] * in[0].detach(); }, {x});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("element 0"), std::string::npos) << r.message;
}
