#include <gtest/gtest.h>

#include <cmath>

#include "geograd/optim/scheduler.h"
#include "geograd/optim/sgd.h"

using namespace geograd;
using namespace geograd::optim;

namespace {
std::vector<double> values(const Schedule& s, double base, int64_t epochs) {
  std::vector<double> out;
  for (int64_t e = 0; e < epochs; ++e) out.push_back(s(base, e));
  return out;
}

void expect_all_near(const std::vector<double>& got, const std::vector<double>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], want[i], 1e-15) << "epoch " << i;
}

Tensor one_param() {
  Tensor t = Tensor::zeros({1}, DType::F64);
  t.set_requires_grad();
  return t;
}
}  // namespace

TEST(Schedule, StepLr) {
  expect_all_near(values(step_lr(3, 0.5), 0.1, 8), {0.1, 0.1, 0.1, 0.05, 0.05, 0.05, 0.025, 0.025});
}

TEST(Schedule, CosineAnnealingClosedForm) {
  const Schedule s = cosine_annealing(10, 0.001);
  EXPECT_DOUBLE_EQ(s(0.1, 0), 0.1);
  EXPECT_NEAR(s(0.1, 5), (0.1 + 0.001) / 2, 1e-15);
  EXPECT_NEAR(s(0.1, 10), 0.001, 1e-15);
  // A quarter period: cos(pi/4) = sqrt(2)/2.
  const Schedule q = cosine_annealing(8, 0.0);
  EXPECT_NEAR(q(1.0, 2), (1 + std::sqrt(0.5)) / 2, 1e-15);
}

TEST(Schedule, MeshcnnConstantThenLinearDecay) {
  // niter 3, niter_decay 4, epoch_count 1: factor 1 - max(0, e - 1) / 5.
  expect_all_near(values(meshcnn_linear_decay(3, 4, 1), 2.0, 7), {2.0, 2.0, 1.6, 1.2, 0.8, 0.4, 0.0});
  // niter 100, niter_decay 100: constant through epoch 98, then falling by 1/101 per epoch.
  const Schedule d = meshcnn_linear_decay(100, 100);
  EXPECT_DOUBLE_EQ(d(0.0002, 98), 0.0002);
  EXPECT_DOUBLE_EQ(d(0.0002, 99), 0.0002 * (1 - 1.0 / 101));
}

TEST(Schedule, LinearWarmupWrapsAnotherSchedule) {
  // Warm-up over 4 epochs from 0.25 on top of step_lr(2, 0.1), base 1.
  const Schedule s = linear_warmup(step_lr(2, 0.1), 4, 0.25);
  expect_all_near(values(s, 1.0, 6), {0.25, 0.4375, 0.1 * 0.625, 0.1 * 0.8125, 0.01, 0.01});
  EXPECT_THROW(linear_warmup(constant_lr(), 0, 0.5), Error);
  EXPECT_THROW(linear_warmup(nullptr, 3, 0.5), Error);
}

TEST(LrScheduler, SetsTheOptimiserLearningRateEachEpoch) {
  Tensor p = one_param();
  SGDOptions o;
  o.lr = 0.4;
  SGD opt({p}, o);
  LrScheduler sched(opt, linear_warmup(constant_lr(), 2, 0.5));
  EXPECT_DOUBLE_EQ(opt.lr(), 0.2);  // epoch 0 applied on construction, as torch does
  sched.step();
  EXPECT_DOUBLE_EQ(opt.lr(), 0.3);
  sched.step();
  EXPECT_DOUBLE_EQ(opt.lr(), 0.4);
  EXPECT_EQ(sched.epoch(), 2);
  EXPECT_DOUBLE_EQ(sched.base_lr(), 0.4);
  sched.set_epoch(0);  // resuming
  EXPECT_DOUBLE_EQ(sched.lr(), 0.2);
}

TEST(LrScheduler, DecayBeyondItsEndClampsAtZero) {
  Tensor p = one_param();
  SGDOptions o;
  o.lr = 1.0;
  SGD opt({p}, o);
  LrScheduler sched(opt, meshcnn_linear_decay(1, 1, 1));
  sched.set_epoch(10);  // the formula would go negative
  EXPECT_EQ(opt.lr(), 0.0);
}
