// Same seed and thread count -> bitwise-identical training, and inference under
// NoGradGuard records no graph.
#include <gtest/gtest.h>

#include <cstring>

#include "geograd/autograd/node.h"
#include "geograd/core/parallel.h"
#include "geograd/nn/nn.h"
#include "geograd/ops/loss.h"
#include "geograd/optim/optim.h"
#include "nn/spirals.h"

using namespace geograd;
using namespace geograd::nn;
using namespace geograd::optim;

namespace {
// Big enough that the parallel paths really split: 256 x 256 weights (65k
// elements per optimiser loop), batch 512 through BatchNorm and Dropout.
std::shared_ptr<MLP> make_net() {
  MLPOptions o;
  o.norm = [](int64_t c) { return std::make_shared<BatchNorm>(c); };
  o.dropout = 0.1;
  return std::make_shared<MLP>(std::vector<int64_t>{2, 256, 256, 2}, o);
}

// Trains from seed 123 and returns every parameter and buffer.
std::map<std::string, Tensor> train_once(int threads) {
  set_num_threads(threads);
  manual_seed(123);
  const geograd::testing::Spirals data = geograd::testing::make_spirals(256, 9);
  auto net = make_net();
  AdamW opt(net->parameters(), AdamWOptions{});
  LrScheduler sched(opt, linear_warmup(cosine_annealing(10), 3, 0.1));
  for (int step = 0; step < 10; ++step) {
    opt.zero_grad();
    cross_entropy(net->forward(data.x), data.labels).backward();
    clip_grad_norm(net->parameters(), 1.0);
    opt.step();
    sched.step();
  }
  return net->state();
}

void expect_bitwise_equal(const std::map<std::string, Tensor>& a, const std::map<std::string, Tensor>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [name, t] : a) {
    const Tensor& u = b.at(name);
    ASSERT_EQ(t.nbytes(), u.nbytes()) << name;
    EXPECT_EQ(0, std::memcmp(t.raw_data(), u.raw_data(), t.nbytes())) << name << " differs";
  }
}
}  // namespace

TEST(Determinism, SameSeedSameThreadsSameBits) {
  const int saved = num_threads();
  for (int threads : {1, 2}) {
    SCOPED_TRACE(threads);
    const auto first = train_once(threads), second = train_once(threads);
    expect_bitwise_equal(first, second);
    EXPECT_EQ(first.at("1.num_batches_tracked").item(), 10);
  }
  set_num_threads(saved);
}

TEST(Determinism, TrainingMovesEveryParameter) {
  // Guards the test above against comparing tensors that never changed.
  const auto trained = train_once(1);
  manual_seed(123);
  const auto initial = make_net()->state();
  for (const auto& [name, b] : initial) {  // parameters and buffers alike
    const Tensor& a = trained.at(name);
    EXPECT_NE(0, std::memcmp(a.raw_data(), b.raw_data(), a.nbytes())) << name << " did not change";
  }
}

TEST(NoGrad, InferenceCreatesNoGraphNodes) {
  auto net = make_net();
  const Tensor x = Tensor::uniform({64, 2}, -1, 1);
  const int64_t before = Node::total_created();
  {
    NoGradGuard no_grad;
    for (bool training : {true, false}) {
      net->train(training);
      const Tensor y = net->forward(x);
      EXPECT_FALSE(y.requires_grad());
    }
  }
  EXPECT_EQ(Node::total_created(), before);
  // The same forward with grad mode on does record nodes (so the check above can fail).
  const Tensor y = net->forward(x);
  EXPECT_TRUE(y.requires_grad());
  EXPECT_GT(Node::total_created(), before);
}
