// PointNet: T-Net initialisation, the orthogonality regulariser's value and
// gradient, parameter counts against the reference, forward shapes, batch
// checks, eval-mode independence of batch composition and dropout, and a short
// overfit on a fixed batch.
#include <gtest/gtest.h>

#include <cmath>

#include "geograd/autograd/gradcheck.h"
#include "geograd/core/random.h"
#include "geograd/models/pointnet/blocks.h"
#include "geograd/models/pointnet/pointnet.h"
#include "geograd/ops/elementwise.h"
#include "geograd/ops/shape.h"
#include "models/points_test_data.h"

using namespace geograd;
using namespace geograd::models::pointnet;

using geograd::testing::fit_fixed_batch;
using geograd::testing::random_batch;

namespace {

PointModelConfig cls_config(int classes) {
  PointModelConfig c;
  c.architecture = "pointnet";
  c.num_classes = classes;
  return c;
}

std::vector<double> values(const Tensor& t) { return t.to(DType::F64).to_vector<double>(); }

double max_abs_diff(const Tensor& a, const Tensor& b) {
  const auto x = values(a), y = values(b);
  double d = 0;
  for (size_t i = 0; i < x.size(); ++i) d = std::max(d, std::abs(x[i] - y[i]));
  return d;
}

}  // namespace

TEST(TNet, StartsAtIdentity) {
  TNet tnet(3);
  const Tensor t = tnet.forward(random_batch(4, 16, 1).xyz);
  ASSERT_EQ(t.shape(), Shape({4, 3, 3}));
  const auto v = values(t);
  for (int b = 0; b < 4; ++b)
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) EXPECT_EQ(v[b * 9 + i * 3 + j], i == j ? 1.0 : 0.0);
}

TEST(TNet, RejectsWrongWidth) {
  TNet tnet(64);
  try {
    tnet.forward(Tensor::zeros(Shape{2, 8, 3}));
    FAIL() << "no error";
  } catch (const ShapeError& e) {
    EXPECT_NE(std::string(e.what()).find("TNet(64)"), std::string::npos) << e.what();
  }
}

TEST(OrthogonalityLoss, ZeroOnRotations) {
  const double c = std::cos(0.7), s = std::sin(0.7);
  // A rotation about z and a reflection: both orthogonal.
  const Tensor a = Tensor::from_vector<double>({c, -s, 0, s, c, 0, 0, 0, 1, 1, 0, 0, 0, -1, 0, 0, 0, 1}, Shape{2, 3, 3});
  EXPECT_NEAR(orthogonality_loss(a).item(), 0.0, 1e-14);
}

TEST(OrthogonalityLoss, SquaredFrobeniusHalvedAndSummedOverBatch) {
  // diag(2, 1, 1): A A^T - I = diag(3, 0, 0) -> 0.5 * 9; 2 I: 3 I -> 0.5 * 27.
  const Tensor a = Tensor::from_vector<double>({2, 0, 0, 0, 1, 0, 0, 0, 1, 2, 0, 0, 0, 2, 0, 0, 0, 2}, Shape{2, 3, 3});
  EXPECT_DOUBLE_EQ(orthogonality_loss(a).item(), 4.5 + 13.5);
  // A general matrix against its value computed by hand in float64.
  const std::vector<double> m{0.3, -1.2, 0.5, 0.9, 0.1, -0.4, 0.2, 0.7, 1.1};
  double want = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double d = (i == j) ? -1.0 : 0.0;
      for (int k = 0; k < 3; ++k) d += m[i * 3 + k] * m[j * 3 + k];
      want += 0.5 * d * d;
    }
  EXPECT_NEAR(orthogonality_loss(Tensor::from_vector(m, Shape{1, 3, 3})).item(), want, 1e-12);
  EXPECT_NEAR(orthogonality_loss(Tensor::from_vector(m, Shape{1, 3, 3}).to(DType::F32)).item(), want, 1e-5);
}

TEST(OrthogonalityLoss, Gradcheck) {
  manual_seed(3);
  const Tensor a = Tensor::uniform(Shape{2, 4, 4}, -1, 1, DType::F64).set_requires_grad();
  const auto r = gradcheck([](const std::vector<Tensor>& in) { return orthogonality_loss(in[0]); }, {a});
  EXPECT_TRUE(r.ok) << r.message;
}

TEST(PointNetClassifier, ParameterCountsMatchTheReference) {
  // The TF reference (conv biases kept, BN gamma/beta counted) has 3,480,049.
  EXPECT_EQ(PointNetClassifier(cls_config(40)).num_parameters(), 3480049);
  PointModelConfig c = cls_config(40);
  c.feature_transform = false;
  EXPECT_EQ(PointNetClassifier(c).num_parameters(), 1622705);
  PointNetOptions vanilla;
  vanilla.input_transform = false;
  EXPECT_EQ(PointNetClassifier(c, vanilla).num_parameters(), 1622705 - 803081);  // minus T-Net(3)
}

TEST(PointNetClassifier, ForwardShapesAndRegulariser) {
  PointNetClassifier net(cls_config(5));
  const Tensor logits = net.forward(random_batch(3, 32, 2));
  EXPECT_EQ(logits.shape(), Shape({3, 5}));
  EXPECT_EQ(net.input_transform.shape(), Shape({3, 3, 3}));
  ASSERT_EQ(net.feature_transform.shape(), Shape({3, 64, 64}));
  // Both T-Nets start at I: the regulariser starts at exactly 0.
  ASSERT_TRUE(net.auxiliary_loss().defined());
  EXPECT_EQ(net.auxiliary_loss().item(), 0.0);
  // Away from I, the auxiliary loss is the weighted regulariser of the feature transform.
  const auto params = net.named_parameters();
  for (const auto& [name, p] : params)
    if (name == "feature_tnet.out.bias") Tensor(p).fill(0.01);
  net.forward(random_batch(3, 32, 2));
  const double want = 0.001 * orthogonality_loss(net.feature_transform.detach()).item();
  EXPECT_GT(want, 0.0);
  EXPECT_NEAR(net.auxiliary_loss().item(), want, 1e-6 * want);
}

TEST(PointNetClassifier, NoFeatureTransformNoAuxiliaryLoss) {
  PointModelConfig c = cls_config(4);
  c.feature_transform = false;
  PointNetClassifier net(c);
  net.forward(random_batch(2, 16, 3));
  EXPECT_FALSE(net.auxiliary_loss().defined());
  EXPECT_FALSE(net.feature_transform.defined());
}

TEST(PointNetClassifier, ExtraFeaturesAndBatchChecks) {
  PointModelConfig c = cls_config(4);
  c.input_features = 3;
  PointNetClassifier net(c);
  PointBatch b = random_batch(2, 16, 4);
  EXPECT_THROW(net.forward(b), ShapeError);  // features missing
  b.features = Tensor::uniform(Shape{2, 16, 3}, -1, 1);
  EXPECT_EQ(net.forward(b).shape(), Shape({2, 4}));
  b.xyz = Tensor::zeros(Shape{2, 16, 2});
  try {
    net.forward(b);
    FAIL() << "no error";
  } catch (const ShapeError& e) {
    EXPECT_NE(std::string(e.what()).find("PointNetClassifier: xyz must be (B, N, 3)"), std::string::npos) << e.what();
  }
}

// In eval mode a sample's logits depend neither on the rest of the batch (BN uses
// running statistics) nor on the dropout probability; in training mode they do.
TEST(PointNetClassifier, TrainAndEvalDifferOnlyByBatchNormAndDropout) {
  PointModelConfig c = cls_config(6);
  c.dropout = 0.2;
  manual_seed(7);
  PointNetClassifier net(c);
  c.dropout = 0.6;
  PointNetClassifier dropped(c);
  // A few training forwards give the BN layers non-trivial running statistics.
  for (uint64_t s = 0; s < 3; ++s) net.forward(random_batch(4, 32, 10 + s));
  dropped.load_state(net.state());
  const PointBatch batch = random_batch(4, 32, 20);
  PointBatch first;
  first.xyz = slice(batch.xyz, 0, 0, 2);
  net.eval(), dropped.eval();
  const Tensor all = net.forward(batch);
  EXPECT_LT(max_abs_diff(slice(all, 0, 0, 2), net.forward(first)), 1e-5);
  EXPECT_EQ(max_abs_diff(all, dropped.forward(batch)), 0.0);
  net.train();
  EXPECT_GT(max_abs_diff(slice(net.forward(batch), 0, 0, 2), net.forward(first)), 1e-3);
}

TEST(PointNetClassifier, OverfitsAFixedBatch) {
  PointModelConfig c = cls_config(4);
  c.dropout = 0.0;
  manual_seed(11);
  PointNetClassifier net(c);
  const PointBatch batch = random_batch(8, 32, 12);
  const Tensor target = Tensor::from_vector<int32_t>({0, 1, 2, 3, 0, 1, 2, 3}, Shape{8});
  const auto [first, last] = fit_fixed_batch(net, batch, target);
  EXPECT_LT(last, 0.5 * first) << "loss " << first << " -> " << last;
}

TEST(PointNetSegmenter, ForwardShapesWithCategory) {
  PointModelConfig c = cls_config(7);
  c.task = geograd::models::Task::Segmentation;
  c.num_categories = 3;
  PointNetSegmenter net(c);
  PointBatch b = random_batch(2, 24, 5);
  EXPECT_THROW(net.forward(b), ShapeError);  // the category is required
  b.category = Tensor::from_vector<float>({0, 1, 0, 1, 0, 0}, Shape{2, 3});
  EXPECT_EQ(net.forward(b).shape(), Shape({2, 24, 7}));
  EXPECT_EQ(net.feature_transform.shape(), Shape({2, 128, 128}));
  EXPECT_TRUE(net.auxiliary_loss().defined());
}

TEST(PointNetSegmenter, OverfitsAFixedBatch) {
  PointModelConfig c = cls_config(3);
  c.task = geograd::models::Task::Segmentation;
  c.dropout = 0.0;
  manual_seed(13);
  PointNetSegmenter net(c);
  const PointBatch batch = random_batch(2, 32, 14);
  // Label = which third of the x range a point lies in: learnable per point.
  std::vector<int32_t> labels;
  const auto xyz = batch.xyz.to_vector<float>();
  for (size_t i = 0; i < xyz.size(); i += 3) labels.push_back(xyz[i] < -0.33f ? 0 : (xyz[i] < 0.33f ? 1 : 2));
  const Tensor target = Tensor::from_vector(labels, Shape{2, 32});
  const auto [first, last] = fit_fixed_batch(net, batch, target);
  EXPECT_LT(last, 0.5 * first) << "loss " << first << " -> " << last;
}

TEST(PointNetBlocks, ScaledNpoint) {
  EXPECT_EQ(scaled_npoint(512, 1024), 512);
  EXPECT_EQ(scaled_npoint(512, 2048), 512);
  EXPECT_EQ(scaled_npoint(512, 64), 32);
  EXPECT_EQ(scaled_npoint(128, 4), 1);
  EXPECT_THROW(scaled_npoint(512, 0), Error);
}
