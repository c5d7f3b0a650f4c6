// End-to-end: an MLP learns the two-spirals problem (not linearly separable:
// 1.5 turns per arm) with Adam and with SGD + momentum.
#include <gtest/gtest.h>

#include <chrono>
#include <memory>

#include "geograd/core/parallel.h"
#include "geograd/nn/nn.h"
#include "geograd/ops/loss.h"
#include "geograd/optim/optim.h"
#include "nn/spirals.h"

using namespace geograd;
using namespace geograd::nn;
using namespace geograd::optim;

namespace {
// A wall-clock bound, for the optimised build: ~0.2-0.4 s measured, 30 s is room
// for a loaded machine. The --sanitize build (-O1, ASan) runs these products two
// orders of magnitude slower (51.6 s for SGD on a 2-core EPYC under load 10), so
// time means nothing there and is not checked.
#if defined(__SANITIZE_ADDRESS__)
constexpr double kMaxSeconds = 1e300;
#else
constexpr double kMaxSeconds = 30.0;
#endif
struct Outcome {
  double first_loss, last_loss, accuracy, seconds;
};

Outcome fit_spirals(const std::function<std::unique_ptr<Optimizer>(std::vector<Tensor>)>& make_optimizer,
                    int steps) {
  // One thread: these 400 x 64 products gain nothing from a second one, and on a
  // loaded machine OpenMP's fork/join per small GEMM costs far more than the math.
  const int saved_threads = num_threads();
  set_num_threads(1);
  const auto start = std::chrono::steady_clock::now();
  manual_seed(0);
  const geograd::testing::Spirals data = geograd::testing::make_spirals(200, 7);
  MLP net({2, 64, 64, 2});
  std::unique_ptr<Optimizer> opt = make_optimizer(net.parameters());
  Outcome out{};
  for (int s = 0; s < steps; ++s) {  // full batch of 400 points
    opt->zero_grad();
    Tensor loss = cross_entropy(net(data.x), data.labels);
    if (s == 0) out.first_loss = loss.item();
    out.last_loss = loss.item();
    loss.backward();
    opt->step();
  }
  net.eval();
  NoGradGuard no_grad;
  out.accuracy = geograd::testing::accuracy(net(data.x), data.labels);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  set_num_threads(saved_threads);
  return out;
}

void report(const char* name, const Outcome& o) {
  std::printf("[ %s ] loss %.4f -> %.4f, training accuracy %.2f%%, %.2f s\n", name, o.first_loss, o.last_loss,
              100 * o.accuracy, o.seconds);
}
}  // namespace

TEST(Training, MlpFitsSpiralsWithAdam) {
  const Outcome o = fit_spirals(
      [](std::vector<Tensor> params) {
        AdamOptions a;
        a.lr = 0.01;
        return std::make_unique<Adam>(std::move(params), a);
      },
      600);
  report("Adam", o);
  EXPECT_GT(o.accuracy, 0.98);
  EXPECT_LT(o.last_loss, 0.1 * o.first_loss);
  EXPECT_LT(o.seconds, kMaxSeconds);
}

TEST(Training, MlpFitsSpiralsWithSgdMomentum) {
  const Outcome o = fit_spirals(
      [](std::vector<Tensor> params) {
        SGDOptions s;
        s.lr = 0.1, s.momentum = 0.9;
        return std::make_unique<SGD>(std::move(params), s);
      },
      1500);
  report("SGD momentum", o);
  EXPECT_GT(o.accuracy, 0.98);
  EXPECT_LT(o.last_loss, 0.1 * o.first_loss);
  EXPECT_LT(o.seconds, kMaxSeconds);
}
