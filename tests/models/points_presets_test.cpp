// Point-model presets and their recipes, the config's JSON form, the metrics,
// and DGCNN's label smoothing expressed through torch's.
#include <gtest/gtest.h>

#include <cmath>

#include "geograd/models/pointcloud/config_json.h"
#include "geograd/models/pointcloud/evaluate.h"
#include "geograd/models/pointcloud/presets.h"
#include "geograd/models/pointcloud/train.h"
#include "geograd/ops/ops.h"

using namespace geograd;
using namespace geograd::models::pointcloud;

TEST(PointPresets, AllSevenExistWithTheReferenceRecipes) {
  std::vector<std::string> names;
  for (const PointPreset& p : point_presets()) names.push_back(p.name);
  EXPECT_EQ(names, (std::vector<std::string>{"dgcnn-cls", "dgcnn-seg", "pointnet-cls", "pointnet-seg",
                                             "pointnet2-ssg-cls", "pointnet2-msg-cls", "pointnet2-seg"}));
  const PointPreset& d = find_point_preset("dgcnn-cls");
  EXPECT_EQ(d.recipe.optimizer, "sgd");
  EXPECT_EQ(d.recipe.lr, 0.1);
  EXPECT_EQ(d.recipe.momentum, 0.9);
  EXPECT_EQ(d.recipe.weight_decay, 1e-4);
  EXPECT_EQ(d.recipe.schedule, "cosine");
  EXPECT_EQ(d.recipe.eta_min, 1e-3);
  EXPECT_EQ(d.recipe.batch_size, 32);
  EXPECT_EQ(d.recipe.label_smoothing, 0.2);
  EXPECT_TRUE(d.recipe.augment.scale_per_axis && d.recipe.augment.shuffle && d.recipe.augment.rotation == Rotation::None);
  EXPECT_EQ(d.recipe.augment.translate, 0.2);
  EXPECT_EQ(d.config.k, 20);
  const PointPreset& p = find_point_preset("pointnet-cls");
  EXPECT_EQ(p.recipe.optimizer, "adam");
  EXPECT_EQ(p.recipe.gamma, 0.7);
  EXPECT_EQ(p.recipe.step_size, 20);
  EXPECT_EQ(p.recipe.lr_floor, 1e-5);
  EXPECT_EQ(p.recipe.augment.rotation, Rotation::Up);
  EXPECT_EQ(p.recipe.augment.jitter_sigma, 0.01);
  EXPECT_EQ(p.recipe.augment.jitter_clip, 0.05);
  const PointPreset& q = find_point_preset("pointnet2-msg-cls");
  EXPECT_EQ(q.config.architecture, "pointnet2_msg");
  EXPECT_EQ(q.recipe.weight_decay, 1e-4);
  EXPECT_EQ(q.recipe.augment.scale_lo, 0.8);
  EXPECT_EQ(q.recipe.augment.scale_hi, 1.25);
  EXPECT_FALSE(q.recipe.augment.scale_per_axis);
  const PointPreset& s2 = find_point_preset("pointnet2-seg");
  EXPECT_EQ(s2.config.task, geograd::models::Task::Segmentation);
  EXPECT_EQ(s2.recipe.epochs, 251);
  EXPECT_EQ(s2.recipe.bn_momentum_gamma, 0.5);
  EXPECT_TRUE(s2.recipe.xavier_set_abstractions);
  EXPECT_FALSE(q.recipe.xavier_set_abstractions);
  EXPECT_EQ(q.recipe.bn_momentum_gamma, 1);
  // DGCNN's segmenter trains as antao97's main_semseg_s3dis.py: 100 epochs, shuffled points only.
  const PointPreset& ds = find_point_preset("dgcnn-seg");
  EXPECT_EQ(ds.recipe.epochs, 100);
  EXPECT_EQ(ds.recipe.lr, 0.1);
  EXPECT_EQ(ds.recipe.schedule, "cosine");
  EXPECT_EQ(ds.recipe.label_smoothing, 0);
  EXPECT_TRUE(ds.recipe.augment.shuffle);
  EXPECT_EQ(ds.recipe.augment.scale_lo, 1);
  EXPECT_EQ(ds.recipe.augment.translate, 0);
  EXPECT_EQ(d.recipe.epochs, 250);
  for (const PointPreset& each : point_presets()) EXPECT_FALSE(each.reference.empty()) << each.name;
  try {
    find_point_preset("dgcnn");
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("dgcnn-cls"), std::string::npos);
  }
}

TEST(PointPresets, OverridesAreAppliedAndChecked) {
  models::TrainRequest r;
  r.preset = "dgcnn-cls";
  r.epochs = 3, r.batch_size = 4, r.options["points"] = int64_t{64}, r.options["k"] = int64_t{8}, r.lr = 0.05;
  r.options["rotate"] = std::string("so3");
  EXPECT_EQ(resolve_preset(r).config.input_features, 0);
  r.options["normals"] = true;
  const PointPreset p = resolve_preset(r);
  EXPECT_EQ(p.config.input_features, 3);
  EXPECT_EQ(p.recipe.augment.rotation, Rotation::So3);
  EXPECT_EQ(p.recipe.augment.translate, 0.2);  // the rest of the augmentation stays
  EXPECT_THROW(parse_rotation("sideways"), Error);
  EXPECT_EQ(p.recipe.epochs, 3);
  EXPECT_EQ(p.recipe.batch_size, 4);
  EXPECT_EQ(p.config.num_points, 64);
  EXPECT_EQ(p.config.k, 8);
  EXPECT_EQ(p.recipe.lr, 0.05);
  r.options["k"] = int64_t{100};
  EXPECT_THROW(resolve_preset(r), Error);
  r.options["k"] = int64_t{8}, r.epochs = 0;
  EXPECT_THROW(resolve_preset(r), Error);
}

TEST(PointConfig, JsonRoundTripAndErrors) {
  PointModelConfig c = find_point_preset("pointnet-seg").config;
  c.num_classes = 8;
  c.input_features = 3;
  c.dropout = 0.25;
  const PointModelConfig back = config_from_json(to_json(c));
  EXPECT_EQ(to_json(back), to_json(c));
  EXPECT_EQ(back.num_classes, 8);
  EXPECT_EQ(back.dropout, 0.25);
  EXPECT_THROW(config_from_json("{"), Error);
  EXPECT_THROW(config_from_json(R"({"architecture": "dgcnn"})"), Error);
  std::string bad = to_json(c);
  bad.replace(bad.find("pointnet"), 8, "resnet50");
  EXPECT_THROW(config_from_json(bad), Error);
  EXPECT_EQ(architecture_family("pointnet2_ssg"), "pointnet2");
  EXPECT_EQ(architecture_family("dgcnn"), "dgcnn");
}

TEST(PointLoss, DgcnnSmoothingMatchesItsTargetFormula) {
  // DGCNN: target = onehot (1 - eps) + (1 - onehot) eps / (C - 1); loss = -sum target * log_softmax.
  const int C = 5;
  const double eps = 0.2;
  const Tensor logits = Tensor::from_vector<double>({0.3, -1.2, 2.0, 0.1, 0.7, 1.5, 0.2, -0.4, 0.0, 0.9}, {2, C});
  const Tensor target = Tensor::from_vector<int32_t>({2, 0}, {2});
  CrossEntropyOptions o;
  o.label_smoothing = torch_label_smoothing(eps, C);
  const double ours = cross_entropy(logits, target, o).item();
  const Tensor logp = log_softmax(logits, -1);
  double expected = 0;
  for (int i = 0; i < 2; ++i)
    for (int c = 0; c < C; ++c) {
      const double t = c == target.data<int32_t>()[i] ? 1 - eps : eps / (C - 1);
      expected -= t * logp.data<double>()[i * C + c] / 2;
    }
  EXPECT_NEAR(ours, expected, 1e-12);
}

TEST(PointMetrics, OverallAndMeanClassAccuracy) {
  // class 0: 3 of 4 right; class 1: 1 of 1; class 2 absent from the truth (not averaged).
  const ClassificationMetrics m = classification_metrics({0, 0, 0, 2, 1}, {0, 0, 0, 0, 1}, 3);
  EXPECT_DOUBLE_EQ(m.accuracy, 4.0 / 5);
  EXPECT_DOUBLE_EQ(m.mean_class_accuracy, (0.75 + 1.0) / 2);
  EXPECT_THROW(classification_metrics({0}, {0, 1}, 2), Error);
}

TEST(PointMetrics, MeanIouCountsAPartAbsentFromBothAsOne) {
  // Cloud 0: truth 0 0 1 1, prediction 0 1 1 1: IoU(0) = 1/2, IoU(1) = 2/3, part 2 absent -> 1.
  // Cloud 1: perfect -> 1.
  const SegmentationMetrics m = segmentation_metrics({0, 1, 1, 1, 2, 2, 0, 0}, {0, 0, 1, 1, 2, 2, 0, 0}, 2, 3);
  EXPECT_DOUBLE_EQ(m.accuracy, 7.0 / 8);
  EXPECT_DOUBLE_EQ(m.miou, ((0.5 + 2.0 / 3 + 1) / 3 + 1) / 2);
  EXPECT_EQ(m.cloud_accuracy, (std::vector<double>{0.75, 1.0}));
}

namespace {
// Predicts part 1 where x > 0, part 0 elsewhere.
class SignOfX : public PointNetwork {
 public:
  Tensor forward(const PointBatch& batch) override {
    const std::vector<float> xyz = batch.xyz.to_vector<float>();
    std::vector<float> logits;
    for (size_t i = 0; i < xyz.size(); i += 3) logits.insert(logits.end(), {-xyz[i], xyz[i]});
    return Tensor::from_vector(logits, Shape{batch.xyz.size(0), batch.xyz.size(1), 2});
  }
};

PointExample line_cloud(std::vector<float> face_x, std::vector<int32_t> face_labels) {
  PointExample ex;
  for (float x : {-1.0f, -0.5f, 0.5f, 1.0f}) ex.xyz.insert(ex.xyz.end(), {x, 0, 0});
  ex.point_labels = {0, 0, 1, 1};
  for (float x : face_x) ex.face_centroids.insert(ex.face_centroids.end(), {x, 0.1f, 0});
  ex.face_labels = std::move(face_labels);
  return ex;
}
}  // namespace

TEST(PointMetrics, FaceAccuracyLabelsEveryFaceByItsNearestPoint) {
  PointModelConfig c;
  c.task = geograd::models::Task::Segmentation, c.num_points = 4, c.num_classes = 2;
  SignOfX net;
  // Cloud 0: the face at -0.4 (part 1) takes the label of the point at -0.5 (0):
  // 3 of 4 faces right. Cloud 1: both faces right.
  std::vector<PointExample> clouds = {line_cloud({-0.9f, -0.4f, 0.6f, 0.1f}, {0, 1, 1, 1}),
                                      line_cloud({-0.7f, 0.8f}, {0, 1})};
  const PointEvalResult r = evaluate(net, clouds, c, 1);
  EXPECT_DOUBLE_EQ(r.accuracy, 1.0);
  ASSERT_TRUE(r.has_faces);
  EXPECT_DOUBLE_EQ(r.face_accuracy, (0.75 + 1.0) / 2);
  clouds[1].face_labels.clear();  // a cloud without faces: no face metric
  EXPECT_FALSE(evaluate(net, clouds, c, 1).has_faces);
}
