// Norm, dropout and MLP modules: their parameters, buffers and names, and that
// the mode (train / eval) picks the behaviour torch's layers have.
#include <gtest/gtest.h>

#include <cmath>

#include "geograd/core/random.h"
#include "geograd/nn/nn.h"
#include "geograd/ops/ops.h"

using namespace geograd;
using namespace geograd::nn;

namespace {
std::vector<std::string> names(const NamedTensors& list) {
  std::vector<std::string> out;
  for (const auto& [n, t] : list) out.push_back(n);
  return out;
}

// Columns of a (4, 2) batch: channel 0 = {1, 2, 3, 6} (mean 3, unbiased var 14/3),
// channel 1 = {0, 0, 4, 4} (mean 2, unbiased var 16/3).
Tensor batch_a() { return Tensor::from_vector<double>({1, 0, 2, 0, 3, 4, 6, 4}, {4, 2}); }
// Channel 0 = {5, 5, 5, 9} (mean 6), channel 1 = {-2, 2, -2, 2} (mean 0).
Tensor batch_b() { return Tensor::from_vector<double>({5, -2, 5, 2, 5, -2, 9, 2}, {4, 2}); }

void expect_near(const std::vector<double>& got, const std::vector<double>& want, double tol = 1e-12) {
  ASSERT_EQ(got.size(), want.size());
  for (size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], want[i], tol) << "index " << i;
}
}  // namespace

TEST(BatchNormLayer, NamesMatchTorch) {
  BatchNorm bn(3);
  EXPECT_EQ(names(bn.named_parameters()), (std::vector<std::string>{"weight", "bias"}));
  EXPECT_EQ(names(bn.named_buffers()),
            (std::vector<std::string>{"running_mean", "running_var", "num_batches_tracked"}));
  EXPECT_EQ(bn.num_batches_tracked.dtype(), DType::I64);
  EXPECT_EQ(bn.num_batches_tracked.dim(), 0);
  BatchNormOptions plain;
  plain.affine = false, plain.track_running_stats = false;
  BatchNorm bare(3, plain);
  EXPECT_TRUE(bare.named_parameters().empty() && bare.named_buffers().empty());
}

TEST(BatchNormLayer, TrainingUpdatesRunningStatsEvalUsesThem) {
  BatchNorm bn(2);
  bn.to(DType::F64);
  bn(batch_a());
  expect_near(bn.running_mean.to_vector<double>(), {0.3, 0.2});
  expect_near(bn.running_var.to_vector<double>(), {0.9 + 0.1 * 14.0 / 3, 0.9 + 0.1 * 16.0 / 3});
  EXPECT_EQ(bn.num_batches_tracked.item(), 1);
  bn.eval();
  const Tensor y = bn(batch_b());
  EXPECT_EQ(bn.num_batches_tracked.item(), 1);  // eval does not count batches
  expect_near(bn.running_mean.to_vector<double>(), {0.3, 0.2});
  const double rv0 = 0.9 + 0.1 * 14.0 / 3;
  EXPECT_NEAR(y.to_vector<double>()[0], (5 - 0.3) / std::sqrt(rv0 + 1e-5), 1e-12);
}

TEST(BatchNormLayer, NoMomentumIsACumulativeAverage) {
  BatchNormOptions o;
  o.momentum = std::nullopt;
  BatchNorm bn(2, o);
  bn.to(DType::F64);
  bn(batch_a());  // factor 1: the first batch's statistics
  expect_near(bn.running_mean.to_vector<double>(), {3, 2});
  bn(batch_b());  // factor 1/2: the average of the two batches
  expect_near(bn.running_mean.to_vector<double>(), {4.5, 1});
  expect_near(bn.running_var.to_vector<double>(), {(14.0 / 3 + 4) / 2, (16.0 / 3 + 16.0 / 3) / 2});
  EXPECT_EQ(bn.num_batches_tracked.item(), 2);
}

TEST(BatchNormLayer, WithoutRunningStatsEvalNormalisesByTheBatch) {
  BatchNormOptions o;
  o.track_running_stats = false;
  BatchNorm bn(2, o);
  bn.to(DType::F64);
  const std::vector<double> train_out = bn(batch_a()).to_vector<double>();
  bn.eval();
  EXPECT_EQ(bn(batch_a()).to_vector<double>(), train_out);
  // Channel 0 of batch_a: (x - 3) / sqrt(3.5 + eps), biased variance 3.5.
  EXPECT_NEAR(train_out[6], 3 / std::sqrt(3.5 + 1e-5), 1e-12);
}

TEST(BatchNormLayer, ChecksChannelCount) {
  BatchNorm bn(3);
  EXPECT_THROW(bn(Tensor::zeros({4, 2})), ShapeError);
}

TEST(GroupNormInstanceNormLayerNorm, ForwardMatchesTheOpsAndNamesMatchTorch) {
  manual_seed(4);
  const Tensor x = Tensor::uniform({2, 5, 6}, -1, 1, DType::F64);
  GroupNorm gn(3, 6);
  gn.to(DType::F64);
  init::uniform(gn.weight, 0.5, 1.5);
  init::uniform(gn.bias, -1, 1);
  EXPECT_EQ(names(gn.named_parameters()), (std::vector<std::string>{"weight", "bias"}));
  EXPECT_EQ(gn(x).to_vector<double>(), group_norm(x, 3, gn.weight, gn.bias, 1e-5).to_vector<double>());
  EXPECT_THROW(GroupNorm(4, 6), Error);

  InstanceNorm in(6);
  EXPECT_TRUE(in.named_parameters().empty());  // affine off by default, as torch
  const std::vector<double> yi = in(x).to_vector<double>();
  double mean = 0;  // sample 0, channel 2 over the 5 points
  for (int n = 0; n < 5; ++n) mean += yi[n * 6 + 2];
  EXPECT_NEAR(mean / 5, 0.0, 1e-12);

  LayerNorm ln(6, 1e-5);
  ln.to(DType::F64);
  EXPECT_EQ(names(ln.named_parameters()), (std::vector<std::string>{"weight", "bias"}));
  const std::vector<double> yl = ln(x).to_vector<double>();
  double row = 0, sq = 0;
  for (int c = 0; c < 6; ++c) row += yl[c], sq += yl[c] * yl[c];
  EXPECT_NEAR(row / 6, 0.0, 1e-12);
  EXPECT_NEAR(sq / 6, 1.0, 1e-4);  // biased variance 1 up to eps
}

TEST(DropoutLayer, ActiveInTrainingIdentityInEval) {
  manual_seed(8);
  Dropout drop(0.25);
  const Tensor x = Tensor::ones({1000});
  const std::vector<float> y = drop(x).to_vector<float>();
  int zeros = 0;
  for (float v : y) {
    EXPECT_TRUE(v == 0.0f || std::abs(v - 1 / 0.75f) < 1e-6f) << v;
    zeros += v == 0.0f;
  }
  EXPECT_NEAR(zeros, 250, 60);
  drop.eval();
  EXPECT_EQ(drop(x).impl(), x.impl());  // identity: the same tensor
  EXPECT_THROW(Dropout(1.0), Error);
}

TEST(MLP, LayersAndNamesFollowTorchSequential) {
  MLP plain({2, 16, 16, 3});
  // Linear, ReLU, Linear, ReLU, Linear
  EXPECT_EQ(plain.size(), 5u);
  EXPECT_EQ(names(plain.named_parameters()), (std::vector<std::string>{"0.weight", "0.bias", "2.weight", "2.bias",
                                                                       "4.weight", "4.bias"}));
  EXPECT_EQ(plain(Tensor::zeros({7, 2})).shape(), (Shape{7, 3}));

  MLPOptions o;
  o.norm = [](int64_t c) { return std::make_shared<BatchNorm>(c); };
  o.dropout = 0.5;
  o.activation.kind = ActivationKind::LeakyRelu;
  o.activation.negative_slope = 0.2;
  o.bias = false;
  MLP full({4, 8, 2}, o);
  // Linear, BatchNorm, LeakyReLU, Dropout, Linear
  ASSERT_EQ(full.size(), 5u);
  EXPECT_NE(std::dynamic_pointer_cast<BatchNorm>(full[1]), nullptr);
  EXPECT_EQ(full.at<Activation>(2)->spec.negative_slope, 0.2);
  EXPECT_NE(std::dynamic_pointer_cast<Dropout>(full[3]), nullptr);
  EXPECT_EQ(names(full.named_parameters()), (std::vector<std::string>{"0.weight", "1.weight", "1.bias", "4.weight"}));
  EXPECT_EQ(names(full.named_buffers()),
            (std::vector<std::string>{"1.running_mean", "1.running_var", "1.num_batches_tracked"}));

  MLPOptions last;
  last.activate_last = true;
  MLP shared({3, 8}, last);  // Linear, ReLU
  ASSERT_EQ(shared.size(), 2u);
  EXPECT_GE(shared(Tensor::uniform({5, 3}, -1, 1)).to_vector<float>()[0], 0.0f);
  EXPECT_THROW(MLP({3}), Error);
}
