// Parameter groups: each group steps exactly as a separate optimiser with that
// group's lr / weight_decay would; schedulers scale every group's own base lr;
// decay_groups leaves rank-0/1 tensors (biases, norms) undecayed.
#include <gtest/gtest.h>

#include <cstring>
#include <functional>
#include <memory>

#include "geograd/core/random.h"
#include "geograd/ops/ops.h"
#include "geograd/optim/adam.h"
#include "geograd/optim/scheduler.h"
#include "geograd/optim/sgd.h"

using namespace geograd;
using namespace geograd::optim;

namespace {
// A weight (4, 3) and a bias (4): the shapes decay_groups tells apart.
std::vector<Tensor> fresh_params() {
  manual_seed(11);
  return {Tensor::normal({4, 3}, 0, 1).set_requires_grad(), Tensor::normal({4}, 0, 1).set_requires_grad()};
}

void backward_loss(const std::vector<Tensor>& p) {
  const Tensor x = Tensor::from_vector<float>({0.5f, -1.f, 2.f, 1.f, 0.f, -0.5f}, {2, 3});
  sum(square(tanh(linear(x, p[0], p[1])) - 0.3)).backward();
}

void expect_same_bits(const Tensor& a, const Tensor& b, const char* what) {
  ASSERT_EQ(a.nbytes(), b.nbytes());
  EXPECT_EQ(0, std::memcmp(a.raw_data(), b.raw_data(), a.nbytes())) << what;
}

// Steps `grouped` (over p) and, in lockstep, one optimiser per parameter (over a
// copy q) made by `single(i, q_i)`, both from the same gradients; then compares.
void expect_groups_match_separate_optimisers(
    const std::function<std::unique_ptr<Optimizer>(std::vector<Tensor>&)>& grouped,
    const std::function<std::unique_ptr<Optimizer>(size_t, const Tensor&)>& single) {
  std::vector<Tensor> p = fresh_params(), q = fresh_params();
  auto a = grouped(p);
  std::vector<std::unique_ptr<Optimizer>> b;
  for (size_t i = 0; i < q.size(); ++i) b.push_back(single(i, q[i]));
  for (int step = 0; step < 5; ++step) {
    a->zero_grad();
    for (auto& o : b) o->zero_grad();
    backward_loss(p);
    backward_loss(q);
    a->step();
    for (auto& o : b) o->step();
  }
  expect_same_bits(p[0], q[0], "weight");
  expect_same_bits(p[1], q[1], "bias");
}
}  // namespace

TEST(ParamGroups, AdamWGroupsStepLikeSeparateOptimisers) {
  expect_groups_match_separate_optimisers(
      [](std::vector<Tensor>& p) {
        AdamWOptions o;
        o.lr = 0.05, o.weight_decay = 0.3;
        return std::make_unique<AdamW>(
            std::vector<ParamGroup>{{{p[0]}, std::nullopt, std::nullopt}, {{p[1]}, 0.01, 0.0}}, o);
      },
      [](size_t i, const Tensor& q) {
        AdamWOptions o;
        o.lr = i == 0 ? 0.05 : 0.01, o.weight_decay = i == 0 ? 0.3 : 0.0;
        return std::make_unique<AdamW>(std::vector<Tensor>{q}, o);
      });
}

TEST(ParamGroups, AdamL2GroupsStepLikeSeparateOptimisers) {
  expect_groups_match_separate_optimisers(
      [](std::vector<Tensor>& p) {
        AdamOptions o;
        o.lr = 0.05, o.amsgrad = true;
        return std::make_unique<Adam>(std::vector<ParamGroup>{{{p[0]}, 0.02, 0.1}, {{p[1]}, {}, {}}}, o);
      },
      [](size_t i, const Tensor& q) {
        AdamOptions o;
        o.lr = i == 0 ? 0.02 : 0.05, o.weight_decay = i == 0 ? 0.1 : 0.0, o.amsgrad = true;
        return std::make_unique<Adam>(std::vector<Tensor>{q}, o);
      });
}

TEST(ParamGroups, SgdGroupsStepLikeSeparateOptimisers) {
  expect_groups_match_separate_optimisers(
      [](std::vector<Tensor>& p) {
        SGDOptions o;
        o.lr = 0.1, o.momentum = 0.9, o.weight_decay = 1e-2;
        return std::make_unique<SGD>(decay_groups(p, 0.2), o);
      },
      [](size_t i, const Tensor& q) {
        SGDOptions o;
        o.lr = 0.1, o.momentum = 0.9, o.weight_decay = i == 0 ? 0.2 : 0.0;
        return std::make_unique<SGD>(std::vector<Tensor>{q}, o);
      });
}

TEST(ParamGroups, DecayGroupsSplitByRank) {
  const std::vector<Tensor> p = {Tensor::zeros({3, 2}), Tensor::zeros({2}), Tensor::scalar(1.0),
                                 Tensor::zeros({2, 2, 2})};
  const auto groups = decay_groups(p, 0.05);
  ASSERT_EQ(groups.size(), 2u);
  ASSERT_EQ(groups[0].params.size(), 2u);
  EXPECT_EQ(groups[0].params[0].impl(), p[0].impl());
  EXPECT_EQ(groups[0].params[1].impl(), p[3].impl());
  EXPECT_EQ(*groups[0].weight_decay, 0.05);
  ASSERT_EQ(groups[1].params.size(), 2u);
  EXPECT_EQ(groups[1].params[0].impl(), p[1].impl());
  EXPECT_EQ(groups[1].params[1].impl(), p[2].impl());
  EXPECT_EQ(*groups[1].weight_decay, 0.0);
  EXPECT_FALSE(groups[0].lr.has_value());
}

TEST(ParamGroups, ParametersAreNumberedAcrossGroupsInOrder) {
  std::vector<Tensor> p = fresh_params();
  Adam adam(std::vector<ParamGroup>{{{p[1]}, 0.1, {}}, {{p[0]}, {}, {}}}, AdamOptions{});
  ASSERT_EQ(adam.params().size(), 2u);
  EXPECT_EQ(adam.params()[0].impl(), p[1].impl());  // group 0 first
  EXPECT_EQ(adam.group(0).begin, 0u);
  EXPECT_EQ(adam.group(1).begin, 1u);
  EXPECT_EQ(adam.group(1).end, 2u);
  EXPECT_DOUBLE_EQ(adam.group(0).lr, 0.1);
  EXPECT_DOUBLE_EQ(adam.group(1).lr, 1e-3);  // the options' default
  backward_loss(p);
  adam.step();
  EXPECT_EQ(adam.state().at("0.exp_avg").shape(), Shape({4}));
  EXPECT_EQ(adam.state().at("1.exp_avg").shape(), Shape({4, 3}));
}

TEST(ParamGroups, SchedulerScalesEachGroupsBaseLr) {
  std::vector<Tensor> p = fresh_params();
  SGDOptions o;
  o.lr = 0.4;
  SGD sgd(std::vector<ParamGroup>{{{p[0]}, {}, {}}, {{p[1]}, 0.04, {}}}, o);
  LrScheduler sched(sgd, step_lr(1, 0.5));
  EXPECT_DOUBLE_EQ(sgd.group(0).lr, 0.4);
  EXPECT_DOUBLE_EQ(sgd.group(1).lr, 0.04);
  sched.step();
  sched.step();
  EXPECT_DOUBLE_EQ(sgd.group(0).lr, 0.1);
  EXPECT_DOUBLE_EQ(sgd.group(1).lr, 0.01);
  EXPECT_EQ(sched.base_lrs(), (std::vector<double>{0.4, 0.04}));
  sched.set_epoch(0);  // resuming
  EXPECT_DOUBLE_EQ(sgd.group(1).lr, 0.04);
  sgd.set_lr(0.3);  // sets every group
  EXPECT_DOUBLE_EQ(sgd.group(0).lr, 0.3);
  EXPECT_DOUBLE_EQ(sgd.group(1).lr, 0.3);
}

TEST(ParamGroups, BadGroupsAreRefused) {
  std::vector<Tensor> p = fresh_params();
  auto message = [](const std::function<void()>& f) {
    try {
      f();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string twice =
      message([&] { SGD(std::vector<ParamGroup>{{{p[0]}, {}, {}}, {{p[0], p[1]}, {}, {}}}, SGDOptions{}); });
  EXPECT_NE(twice.find("appears twice"), std::string::npos) << twice;
  const std::string lr = message([&] { Adam(std::vector<ParamGroup>{{{p[0]}, -1.0, {}}}, AdamOptions{}); });
  EXPECT_NE(lr.find("learning rate -1 for parameter group 0"), std::string::npos) << lr;
  const std::string wd = message([&] { AdamW(std::vector<ParamGroup>{{{p[0]}, {}, {}}, {{p[1]}, {}, -0.5}}); });
  EXPECT_NE(wd.find("weight_decay -0.5 for parameter group 1"), std::string::npos) << wd;
  SGD sgd(p, SGDOptions{});
  const std::string range = message([&] { sgd.set_group_lr(3, 0.1); });
  EXPECT_NE(range.find("no parameter group 3"), std::string::npos) << range;
}
