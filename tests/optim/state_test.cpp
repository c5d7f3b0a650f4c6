// An optimiser's state() / load_state() lets a run stop and continue bit for bit.
#include <gtest/gtest.h>

#include <cstring>
#include <functional>

#include "geograd/core/random.h"
#include "geograd/ops/ops.h"
#include "geograd/optim/adam.h"
#include "geograd/optim/sgd.h"

using namespace geograd;

namespace {
using MakeOptimizer = std::function<std::unique_ptr<optim::Optimizer>(std::vector<Tensor>)>;

std::vector<Tensor> fresh_params() {
  manual_seed(5);
  return {Tensor::normal({8, 3}, 0, 1).set_requires_grad(), Tensor::normal({8}, 0, 1).set_requires_grad()};
}

void train(optim::Optimizer& opt, const std::vector<Tensor>& p, int steps) {
  const Tensor x = Tensor::from_vector<float>({0.5f, -1.f, 2.f, 1.f, 0.f, -0.5f}, {2, 3});
  for (int s = 0; s < steps; ++s) {
    opt.zero_grad();
    sum(square(tanh(linear(x, p[0], p[1])) - 0.3)).backward();
    opt.step();
  }
}

void expect_resume_is_exact(const MakeOptimizer& make) {
  std::vector<Tensor> straight = fresh_params();
  auto a = make(straight);
  train(*a, straight, 10);

  std::vector<Tensor> resumed = fresh_params();
  auto b = make(resumed);
  train(*b, resumed, 4);
  std::map<std::string, Tensor> saved;
  for (const auto& [k, t] : b->state()) saved[k] = t.clone();
  auto c = make(resumed);
  c->load_state(saved);
  train(*c, resumed, 6);
  for (size_t i = 0; i < straight.size(); ++i)
    EXPECT_EQ(0, std::memcmp(straight[i].raw_data(), resumed[i].raw_data(), straight[i].nbytes())) << "param " << i;
}
}  // namespace

TEST(OptimizerState, AdamResumesExactly) {
  expect_resume_is_exact([](std::vector<Tensor> p) {
    optim::AdamOptions o;
    o.lr = 0.05;
    o.amsgrad = true;
    return std::make_unique<optim::Adam>(std::move(p), o);
  });
}

TEST(OptimizerState, SgdWithMomentumResumesExactly) {
  expect_resume_is_exact([](std::vector<Tensor> p) {
    optim::SGDOptions o;
    o.lr = 0.05;
    o.momentum = 0.9;
    o.nesterov = true;
    return std::make_unique<optim::SGD>(std::move(p), o);
  });
}

TEST(OptimizerState, AdamWWithParamGroupsResumesExactly) {
  expect_resume_is_exact([](std::vector<Tensor> p) {
    optim::AdamWOptions o;
    o.lr = 0.05;
    auto groups = optim::decay_groups(p, 0.1);
    groups[1].lr = 0.02;
    return std::make_unique<optim::AdamW>(std::move(groups), o);
  });
}

TEST(OptimizerState, MismatchedStateIsRefusedByName) {
  std::vector<Tensor> p = fresh_params();
  optim::Adam adam(p, {});
  train(adam, p, 1);
  std::map<std::string, Tensor> s = adam.state();
  s["0.exp_avg"] = Tensor::zeros({3, 8});
  try {
    adam.load_state(s);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("0.exp_avg"), std::string::npos) << e.what();
  }
  std::map<std::string, Tensor> extra = adam.state();
  extra["7.exp_avg"] = Tensor::zeros({1});
  EXPECT_THROW(adam.load_state(extra), Error);
}
