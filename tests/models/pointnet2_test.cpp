// PointNet++: the set abstraction's fused first layer against the grouped
// tensor built explicitly (values and gradients), group_all and MSG shapes,
// feature propagation, the npoint check, parameter counts against the
// reference, network shapes and a short overfit on a fixed batch.
#include <gtest/gtest.h>

#include <cmath>

#include "geograd/core/random.h"
#include "geograd/models/pointnet/blocks.h"
#include "geograd/models/pointnet/pointnet2.h"
#include "geograd/ops/elementwise.h"
#include "geograd/ops/reduce.h"
#include "geograd/ops/shape.h"
#include "geograd/points/sampling.h"
#include "models/points_test_data.h"

using namespace geograd;
using namespace geograd::models::pointnet;
using geograd::models::pointcloud::PointBatch;
using geograd::models::pointcloud::PointModelConfig;

using geograd::testing::fit_fixed_batch;
using geograd::testing::random_batch;

using geograd::testing::max_abs_diff;

namespace {

PointModelConfig config(const std::string& arch, int classes, int num_points) {
  PointModelConfig c;
  c.architecture = arch;
  c.num_classes = classes;
  c.num_points = num_points;
  return c;
}

}  // namespace

// The reference's computation, written out: grouped [p_j - c, f_j] (B, M, S, 3 + C)
// through the whole shared MLP, then max over the group.
TEST(SetAbstraction, FusedFirstLayerEqualsExplicitGrouping) {
  manual_seed(21);
  const int64_t B = 2, N = 40, C = 5, M = 10, S = 6;
  SetAbstraction sa(M, {{0.5, static_cast<int>(S), {8, 12}}}, C);
  sa.to(DType::F64);
  Tensor xyz = Tensor::uniform(Shape{B, N, 3}, 0, 1, DType::F64).set_requires_grad();
  Tensor feats = Tensor::normal(Shape{B, N, C}, 0, 1, DType::F64).set_requires_grad();
  const Tensor R = Tensor::normal(Shape{B, M, 12}, 0, 1, DType::F64);

  const PointSet out = sa.forward({xyz, feats});
  sum(out.features * R).backward();
  const Tensor gx = xyz.grad().clone(), gf = feats.grad().clone(), gw = sa.branches[0]->mlp->parameters()[0].grad().clone();
  xyz.zero_grad(), feats.zero_grad(), sa.zero_grad();

  const Tensor centres = gather_points(xyz, geograd::points::farthest_point_sample(xyz.detach(), M), "test");
  const Tensor idx = geograd::points::ball_query(xyz.detach(), centres.detach(), 0.5, S);
  const Tensor local = gather_points(xyz, idx, "test") - unsqueeze(centres, 2);
  const Tensor grouped = reshape(concat({local, gather_points(feats, idx, "test")}, -1), {B, M * S, 3 + C});
  const Tensor want = max(reshape(sa.branches[0]->mlp->forward(grouped), {B, M, S, 12}), {2});
  sum(want * R).backward();

  EXPECT_LT(max_abs_diff(out.xyz, centres), 1e-15);
  EXPECT_LT(max_abs_diff(out.features, want), 1e-12);
  EXPECT_LT(max_abs_diff(gx, xyz.grad()), 1e-12);
  EXPECT_LT(max_abs_diff(gf, feats.grad()), 1e-12);
  EXPECT_LT(max_abs_diff(gw, sa.branches[0]->mlp->parameters()[0].grad()), 1e-12);
}

TEST(SetAbstraction, GroupAllAndMsgShapes) {
  manual_seed(22);
  const Tensor xyz = Tensor::uniform(Shape{3, 32, 3}, -1, 1);
  const Tensor feats = Tensor::normal(Shape{3, 32, 7}, 0, 1);
  SetAbstraction all(std::vector<int64_t>{16, 24}, 7);
  const PointSet g = all.forward({xyz, feats});
  EXPECT_EQ(g.xyz.shape(), Shape({3, 1, 3}));
  EXPECT_EQ(g.xyz.to_vector<float>(), std::vector<float>(9, 0.0f));
  EXPECT_EQ(g.features.shape(), Shape({3, 1, 24}));
  SetAbstraction msg(8, {{0.2, 4, {8}}, {0.4, 8, {8, 16}}, {0.8, 16, {4, 4, 6}}}, 7);
  EXPECT_EQ(msg.out_channels, 8 + 16 + 6);
  const PointSet m = msg.forward({xyz, feats});
  EXPECT_EQ(m.xyz.shape(), Shape({3, 8, 3}));
  EXPECT_EQ(m.features.shape(), Shape({3, 8, 30}));
  // Without input features only the local xyz is grouped.
  SetAbstraction bare(8, {{0.4, 8, {8}}}, 0);
  EXPECT_EQ(bare.forward({xyz, Tensor()}).features.shape(), Shape({3, 8, 8}));
  EXPECT_THROW(bare.forward({xyz, feats}), ShapeError);
}

TEST(SetAbstraction, MoreCentresThanPointsIsAClearError) {
  SetAbstraction sa(64, {{0.2, 8, {8}}}, 0);
  try {
    sa.forward({Tensor::uniform(Shape{2, 32, 3}, -1, 1), Tensor()});
    FAIL() << "no error";
  } catch (const ShapeError& e) {
    EXPECT_NE(std::string(e.what()).find("64 centres asked of a cloud of 32 points"), std::string::npos) << e.what();
  }
}

TEST(FeaturePropagation, InterpolatesAndCopiesASinglePoint) {
  manual_seed(23);
  const Tensor fine = Tensor::uniform(Shape{2, 20, 3}, -1, 1);
  const Tensor skip = Tensor::normal(Shape{2, 20, 4}, 0, 1);
  FeaturePropagation fp(4 + 6, {8, 5});
  const Tensor coarse = slice(fine, 1, 0, 5);
  EXPECT_EQ(fp.forward(fine, skip, coarse, Tensor::normal(Shape{2, 5, 6}, 0, 1)).shape(), Shape({2, 20, 5}));
  // One coarse point (the group_all level): every fine point gets its features,
  // the same as when that point is repeated three times (equal weights).
  fp.eval();
  const Tensor one = Tensor::normal(Shape{2, 1, 6}, 0, 1);
  const Tensor three_xyz = concat({slice(fine, 1, 0, 1), slice(fine, 1, 0, 1) + Tensor::scalar(2.0f),
                                   slice(fine, 1, 0, 1) - Tensor::scalar(2.0f)}, 1);
  const Tensor three_feats = concat({one, one, one}, 1);
  EXPECT_LT(max_abs_diff(fp.forward(fine, skip, slice(fine, 1, 0, 1), one),
                         fp.forward(fine, skip, three_xyz, three_feats)), 1e-5);
  EXPECT_THROW(fp.forward(fine, Tensor(), coarse, Tensor::normal(Shape{2, 5, 6}, 0, 1)), ShapeError);
}

TEST(PointNet2, ParameterCountsMatchTheReference) {
  EXPECT_EQ(PointNet2Classifier(config("pointnet2_ssg", 40, 1024)).num_parameters(), 1475688);
  EXPECT_EQ(PointNet2Classifier(config("pointnet2_msg", 40, 1024)).num_parameters(), 1747368);
  EXPECT_THROW(PointNet2Classifier(config("pointnet3", 40, 1024)), Error);
}

TEST(PointNet2, ClassifierShapesOnSmallClouds) {
  for (const char* arch : {"pointnet2_ssg", "pointnet2_msg"}) {
    PointModelConfig c = config(arch, 5, 64);
    c.input_features = 3;
    PointNet2Classifier net(c);
    PointBatch b = random_batch(2, 64, 24);
    b.features = Tensor::normal(Shape{2, 64, 3}, 0, 1);
    EXPECT_EQ(net.forward(b).shape(), Shape({2, 5})) << arch;
    EXPECT_FALSE(net.auxiliary_loss().defined());
  }
}

TEST(PointNet2, SegmenterShapesWithCategory) {
  PointModelConfig c = config("pointnet2_ssg", 6, 64);
  c.task = geograd::models::Task::Segmentation;
  c.num_categories = 4;
  c.input_features = 3;
  PointNet2Segmenter net(c);
  PointBatch b = random_batch(2, 64, 25);
  b.features = Tensor::normal(Shape{2, 64, 3}, 0, 1);
  b.category = Tensor::from_vector<float>({0, 0, 1, 0, 1, 0, 0, 0}, Shape{2, 4});
  EXPECT_EQ(net.forward(b).shape(), Shape({2, 64, 6}));
}

TEST(PointNet2, ClassifierOverfitsAFixedBatch) {
  PointModelConfig c = config("pointnet2_ssg", 4, 64);
  c.dropout = 0.0;
  manual_seed(26);
  PointNet2Classifier net(c);
  const PointBatch batch = random_batch(8, 64, 27);
  const Tensor target = Tensor::from_vector<int32_t>({0, 1, 2, 3, 0, 1, 2, 3}, Shape{8});
  const auto [first, last] = fit_fixed_batch(net, batch, target);
  EXPECT_LT(last, 0.5 * first) << "loss " << first << " -> " << last;
}
