// Each optimiser's first steps against values computed independently here: by
// hand for the one-parameter problems, by a plain scalar loop of the published
// formula for the vector problems.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>

#include "geograd/core/parallel.h"
#include "geograd/core/random.h"
#include "geograd/ops/ops.h"
#include "geograd/optim/adam.h"
#include "geograd/optim/sgd.h"

using namespace geograd;
using namespace geograd::optim;

namespace {
Tensor param(std::vector<double> v) {
  Tensor t = Tensor::from_vector(v, Shape{static_cast<int64_t>(v.size())});
  t.set_requires_grad();
  return t;
}

// loss = sum(c * p^2) / 2, so grad = c * p: an anisotropic quadratic.
const std::vector<double> kCurv = {1.0, 4.0, 0.25};
void backward_quadratic(const Tensor& p) {
  Tensor c = Tensor::from_vector(std::vector<double>(kCurv.begin(), kCurv.begin() + p.numel()), p.shape());
  (sum(c * square(p)) * 0.5).backward();
}

void run_steps(Optimizer& opt, const Tensor& p, int steps, std::vector<std::vector<double>>& trace) {
  for (int s = 0; s < steps; ++s) {
    opt.zero_grad();
    backward_quadratic(p);
    opt.step();
    trace.push_back(p.to_vector<double>());
  }
}

void expect_traces_near(const std::vector<std::vector<double>>& got, const std::vector<std::vector<double>>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (size_t s = 0; s < got.size(); ++s)
    for (size_t k = 0; k < got[s].size(); ++k)
      EXPECT_NEAR(got[s][k], want[s][k], 1e-13 * (1 + std::abs(want[s][k]))) << "step " << s << " element " << k;
}

// Scalar reference of torch's Adam / AdamW for the quadratic above.
std::vector<std::vector<double>> adam_reference(std::vector<double> p, int steps, double lr, double b1, double b2,
                                                double eps, double wd, bool decoupled, bool amsgrad) {
  std::vector<double> m(p.size(), 0), v(p.size(), 0), vmax(p.size(), 0);
  std::vector<std::vector<double>> trace;
  for (int t = 1; t <= steps; ++t) {
    for (size_t k = 0; k < p.size(); ++k) {
      double g = kCurv[k] * p[k];
      if (decoupled) p[k] *= 1 - lr * wd;
      else g += wd * p[k];
      m[k] = b1 * m[k] + (1 - b1) * g;
      v[k] = b2 * v[k] + (1 - b2) * g * g;
      vmax[k] = std::max(vmax[k], v[k]);
      const double vhat = (amsgrad ? vmax[k] : v[k]) / (1 - std::pow(b2, t));
      const double mhat = m[k] / (1 - std::pow(b1, t));
      p[k] -= lr * mhat / (std::sqrt(vhat) + eps);
    }
    trace.push_back(p);
  }
  return trace;
}
}  // namespace

TEST(SGD, PlainStepsByHand) {
  Tensor p = param({1.0});
  SGDOptions o;
  o.lr = 0.1;
  SGD opt({p}, o);
  std::vector<std::vector<double>> trace;
  run_steps(opt, p, 2, trace);  // g = p: p1 = 0.9, p2 = 0.81
  EXPECT_DOUBLE_EQ(trace[0][0], 0.9);
  EXPECT_DOUBLE_EQ(trace[1][0], 0.81);
}

TEST(SGD, MomentumStepsByHand) {
  // g = p, lr 0.1, momentum 0.9: b1 = 1, p1 = 0.9; b2 = 0.9 + 0.9 = 1.8, p2 = 0.72;
  // b3 = 1.62 + 0.72 = 2.34, p3 = 0.486.
  Tensor p = param({1.0});
  SGDOptions o;
  o.lr = 0.1, o.momentum = 0.9;
  SGD opt({p}, o);
  std::vector<std::vector<double>> trace;
  run_steps(opt, p, 3, trace);
  EXPECT_NEAR(trace[0][0], 0.9, 1e-15);
  EXPECT_NEAR(trace[1][0], 0.72, 1e-15);
  EXPECT_NEAR(trace[2][0], 0.486, 1e-15);
}

TEST(SGD, NesterovStepsByHand) {
  // g = p, lr 0.1, momentum 0.9: b1 = 1, d = 1 + 0.9 = 1.9, p1 = 0.81;
  // g = 0.81, b2 = 0.9 + 0.81 = 1.71, d = 0.81 + 1.539 = 2.349, p2 = 0.5751.
  Tensor p = param({1.0});
  SGDOptions o;
  o.lr = 0.1, o.momentum = 0.9, o.nesterov = true;
  SGD opt({p}, o);
  std::vector<std::vector<double>> trace;
  run_steps(opt, p, 2, trace);
  EXPECT_NEAR(trace[0][0], 0.81, 1e-15);
  EXPECT_NEAR(trace[1][0], 0.5751, 1e-15);
}

TEST(SGD, WeightDecayAndDampeningByHand) {
  // g = p, wd 0.5 -> d = 1.5 p; lr 0.1, momentum 0.5, dampening 0.5.
  // step 1: d = 1.5, b = 1.5 (no dampening on the first step), p1 = 0.85
  // step 2: d = 1.275, b = 0.75 + 0.6375 = 1.3875, p2 = 0.71125
  Tensor p = param({1.0});
  SGDOptions o;
  o.lr = 0.1, o.momentum = 0.5, o.dampening = 0.5, o.weight_decay = 0.5;
  SGD opt({p}, o);
  std::vector<std::vector<double>> trace;
  run_steps(opt, p, 2, trace);
  EXPECT_NEAR(trace[0][0], 0.85, 1e-15);
  EXPECT_NEAR(trace[1][0], 0.71125, 1e-15);
}

TEST(SGD, RejectsBadSettings) {
  Tensor p = param({1.0});
  SGDOptions o;
  o.nesterov = true;  // without momentum
  EXPECT_THROW(SGD({p}, o), Error);
  o.nesterov = false, o.lr = -1;
  EXPECT_THROW(SGD({p}, o), Error);
  o.lr = 0.1;
  EXPECT_THROW(SGD({p, p}, o), Error);  // listed twice
  EXPECT_THROW(SGD({p * 2.0}, o), Error);  // not a leaf
}

TEST(Adam, FirstStepIsLrTimesSignByHand) {
  // After one step m_hat = g and v_hat = g^2, so p1 = p0 - lr * g / (|g| + eps).
  Tensor p = param({2.0, -0.5, 0.0});
  AdamOptions o;
  o.lr = 0.01;
  Adam opt({p}, o);
  backward_quadratic(p);
  opt.step();
  const std::vector<double> got = p.to_vector<double>();
  EXPECT_NEAR(got[0], 2.0 - 0.01 * 2.0 / (2.0 + 1e-8), 1e-15);
  EXPECT_NEAR(got[1], -0.5 + 0.01 * 2.0 / (2.0 + 1e-8), 1e-15);
  EXPECT_EQ(got[2], 0.0);  // zero gradient: m = 0, no movement
}

TEST(Adam, StepsMatchTheFormula) {
  const std::vector<double> p0 = {2.0, -0.5, 0.3};
  Tensor p = param(p0);
  AdamOptions o;
  o.lr = 0.05, o.beta1 = 0.8, o.beta2 = 0.95, o.eps = 1e-6;
  Adam opt({p}, o);
  std::vector<std::vector<double>> trace;
  run_steps(opt, p, 5, trace);
  expect_traces_near(trace, adam_reference(p0, 5, 0.05, 0.8, 0.95, 1e-6, 0.0, false, false));
}

TEST(Adam, L2WeightDecayIsInTheGradient) {
  const std::vector<double> p0 = {2.0, -0.5, 0.3};
  Tensor p = param(p0);
  AdamOptions o;
  o.lr = 0.05, o.weight_decay = 0.1;
  Adam opt({p}, o);
  std::vector<std::vector<double>> trace;
  run_steps(opt, p, 4, trace);
  expect_traces_near(trace, adam_reference(p0, 4, 0.05, 0.9, 0.999, 1e-8, 0.1, false, false));
}

TEST(Adam, AmsgradKeepsTheLargestSecondMoment) {
  const std::vector<double> p0 = {2.0, -0.5, 0.3};
  Tensor p = param(p0);
  AdamOptions o;
  o.lr = 0.3, o.beta2 = 0.5, o.amsgrad = true;  // big steps shrink g, so v falls and vmax matters
  Adam opt({p}, o);
  std::vector<std::vector<double>> trace;
  run_steps(opt, p, 6, trace);
  const auto want = adam_reference(p0, 6, 0.3, 0.9, 0.5, 1e-8, 0.0, false, true);
  expect_traces_near(trace, want);
  const auto plain = adam_reference(p0, 6, 0.3, 0.9, 0.5, 1e-8, 0.0, false, false);
  EXPECT_GT(std::abs(plain[5][0] - want[5][0]), 1e-6);  // the case really exercises amsgrad
}

TEST(AdamW, FirstStepByHandAndLaterStepsByFormula) {
  // p1 = p0 * (1 - lr * wd) - lr * g0 / (|g0| + eps), g0 taken before the decay.
  const std::vector<double> p0 = {2.0, -0.5, 0.3};
  Tensor p = param(p0);
  AdamWOptions o;
  o.lr = 0.1;
  EXPECT_EQ(o.weight_decay, 0.01);  // torch's AdamW default
  AdamW opt({p}, o);
  std::vector<std::vector<double>> trace;
  run_steps(opt, p, 4, trace);
  EXPECT_NEAR(trace[0][0], 2.0 * (1 - 0.001) - 0.1 * 2.0 / (2.0 + 1e-8), 1e-15);
  EXPECT_NEAR(trace[0][1], -0.5 * (1 - 0.001) + 0.1 * 2.0 / (2.0 + 1e-8), 1e-15);
  expect_traces_near(trace, adam_reference(p0, 4, 0.1, 0.9, 0.999, 1e-8, 0.01, true, false));
}

TEST(Optimizer, SkipsParametersWithoutGradAndHonoursSetLr) {
  Tensor a = param({1.0}), b = param({1.0});
  SGDOptions o;
  o.lr = 0.5;
  SGD opt({a, b}, o);
  sum(a * a).backward();  // only a gets a gradient: 2a
  opt.set_lr(0.25);
  opt.step();
  EXPECT_DOUBLE_EQ(a.item(), 0.5);
  EXPECT_DOUBLE_EQ(b.item(), 1.0);
  EXPECT_THROW(opt.set_lr(NAN), Error);
  opt.zero_grad();
  EXPECT_FALSE(a.grad().defined());
}

TEST(Optimizer, Float32ParametersFollowTheDoubleReference) {
  const std::vector<double> p0 = {2.0, -0.5, 0.3};
  Tensor p = Tensor::from_vector<float>({2.0f, -0.5f, 0.3f}, {3});
  p.set_requires_grad();
  AdamOptions o;
  o.lr = 0.05;
  Adam opt({p}, o);
  for (int s = 0; s < 5; ++s) {
    opt.zero_grad();
    Tensor c = Tensor::from_vector<float>({1.0f, 4.0f, 0.25f}, {3});
    (sum(c * square(p)) * 0.5).backward();
    opt.step();
  }
  const auto want = adam_reference({2.0, -0.5, static_cast<double>(0.3f)}, 5, 0.05, 0.9, 0.999, 1e-8, 0, false, false);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(p.to_vector<float>()[k], want[4][k], 1e-6);
}

TEST(Optimizer, ParallelUpdateIsIndependentOfThreadCount) {
  // 300k elements: well above the parallel grain, so two threads really split the loop.
  auto run = [](int threads, bool adam) {
    set_num_threads(threads);
    manual_seed(5);
    Tensor p = Tensor::uniform({300000}, -1, 1);
    p.set_requires_grad();
    std::unique_ptr<Optimizer> opt;
    if (adam) {
      AdamWOptions o;
      o.lr = 0.01;
      opt = std::make_unique<AdamW>(std::vector<Tensor>{p}, o);
    } else {
      SGDOptions o;
      o.lr = 0.1, o.momentum = 0.9, o.nesterov = true, o.weight_decay = 1e-4;
      opt = std::make_unique<SGD>(std::vector<Tensor>{p}, o);
    }
    for (int s = 0; s < 3; ++s) {
      opt->zero_grad();
      sum(square(p) * p).backward();
      opt->step();
    }
    return p.to_vector<float>();
  };
  const int saved = num_threads();
  for (bool adam : {false, true}) {
    const auto one = run(1, adam), two = run(2, adam);
    EXPECT_EQ(0, std::memcmp(one.data(), two.data(), one.size() * sizeof(float))) << (adam ? "AdamW" : "SGD");
  }
  set_num_threads(saved);
}
