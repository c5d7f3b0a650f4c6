// Training point models end to end with a tiny network: accuracy improves on a
// separable toy set, the run's files appear, resume continues bit for bit,
// checkpoints round-trip with their metadata.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>

#include "geograd/core/random.h"
#include "geograd/io/checkpoint.h"
#include "geograd/io/mesh_io.h"
#include "geograd/models/pointnet/set_abstraction.h"
#include "geograd/models/pointcloud/config_json.h"
#include "geograd/models/pointcloud/data.h"
#include "geograd/models/pointcloud/evaluate.h"
#include "geograd/models/pointcloud/inference.h"
#include "geograd/models/pointcloud/model_file.h"
#include "geograd/models/pointcloud/train.h"
#include "geograd/nn/norm.h"
#include "io/io_test_util.h"
#include "models/points_test_data.h"

using namespace geograd;
using namespace geograd::models::pointcloud;
using geograd::testing::ScratchDir;

namespace {
const NetworkBuilder kTiny = [](const PointModelConfig& c) -> std::unique_ptr<PointNetwork> {
  return std::make_unique<geograd::testing::TinyPointNetwork>(c);
};

models::TrainRequest toy_request(const ScratchDir& dir, const std::string& out) {
  geograd::testing::write_toy_dataset(dir.path() / "toy", 12, 6, 64);
  models::TrainRequest r;
  r.preset = "pointnet-cls";
  r.data_dir = (dir.path() / "toy").string();
  r.out_path = out.empty() ? "" : dir.file(out);
  r.epochs = 2;
  r.batch_size = 6;
  r.options["points"] = int64_t{64};
  r.lr = 0.05;
  r.seed = 11;
  r.quiet = true;
  return r;
}

// The shipped 12-mesh human_seg subset in batches of 6, into dir/seg.safetensors.
models::TrainRequest human_seg_mini_request(const ScratchDir& dir, const std::string& preset, int epochs, int points) {
  models::TrainRequest r;
  r.preset = preset;
  r.data_dir = std::string(GEOGRAD_REPO_DATA) + "/human_seg_mini";
  r.out_path = dir.file("seg.safetensors");
  r.epochs = epochs;
  r.batch_size = 6;
  r.options["points"] = int64_t{points};
  r.quiet = true;
  return r;
}
}  // namespace

TEST(PointTrain, TwoEpochsLearnASeparableToySet) {
  ScratchDir dir;
  const models::TrainRequest req = toy_request(dir, "toy.safetensors");
  // The untrained network, built as train_points builds it.
  PointModelConfig c = resolve_preset(req).config;
  c.num_classes = 2;
  manual_seed(req.seed);
  auto untrained = kTiny(c);
  CloudOptions o;
  o.num_points = 64;
  o.seed = req.seed;
  const std::vector<PointExample> test = load_split(models::list_point_split(req.data_dir, "test", geograd::models::Task::Classification), geograd::models::Task::Classification, o);
  const double before = evaluate(*untrained, test, c, 8).accuracy;

  const train::TrainSummary s = train_points(req, kTiny);
  ASSERT_EQ(s.epochs.size(), 2u);
  EXPECT_LT(s.epochs[1].loss, s.epochs[0].loss);
  EXPECT_TRUE(s.last().test.count("mean_class_accuracy"));
  PointModel best = load_point_model(req.out_path, nullptr, kTiny);
  const PointEvalResult after = evaluate(*best.net, test, best.config, 8);
  EXPECT_LE(before, 0.75) << "the untrained network already separates the toy set: the test would prove nothing";
  EXPECT_GT(after.accuracy, before);
  EXPECT_GE(after.accuracy, 0.9) << "before training " << before;
  EXPECT_DOUBLE_EQ(after.accuracy, s.best_accuracy);
  EXPECT_EQ(after.clouds, 12);

  EXPECT_TRUE(std::filesystem::exists(train::last_checkpoint_path(req.out_path)));
  EXPECT_TRUE(std::filesystem::exists(train::curves_path(req.out_path)));
  EXPECT_EQ(geograd::testing::count_nonempty_lines(train::metrics_path(req.out_path)), 2);
  EXPECT_EQ(best.class_names, (std::vector<std::string>{"disc", "line"}));
  EXPECT_EQ(best.preset, "pointnet-cls");
  EXPECT_EQ(best.info.seed, 11u);
  EXPECT_EQ(best.info.extra.at("num_points"), "64");
  EXPECT_EQ(best.info.extra.at("task"), "cls");

  // Inference on the files themselves agrees with the evaluation.
  std::vector<std::string> files;
  for (const PointExample& ex : test) files.push_back(ex.path);
  const std::vector<CloudClassification> r = classify_files(best, collect_point_files({req.data_dir + "/line/test"}));
  ASSERT_EQ(r.size(), 6u);
  int line_right = 0;
  for (const CloudClassification& each : r) line_right += each.label == 1;
  EXPECT_GE(line_right, 5);
  for (const CloudClassification& each : r) EXPECT_EQ(each.warnings, std::vector<std::string>{}) << each.path;

  // A line 1 unit long, 10^5 from the origin: float32 keeps 128 steps along it,
  // so the model sees rounding noise. It still gets an answer, with a warning.
  std::ofstream far(dir.file("far_line.xyz"));
  for (int i = 0; i < 64; ++i) far << "100000 " << std::setprecision(9) << 100000 + i / 64.0 << " 100000\n";
  far.close();
  const std::vector<CloudClassification> f = classify_files(best, {dir.file("far_line.xyz")});
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].error, "");
  ASSERT_EQ(f[0].warnings.size(), 1u);
  EXPECT_NE(f[0].warnings[0].find(dir.file("far_line.xyz") + ": its points lie within"), std::string::npos)
      << f[0].warnings[0];
}

TEST(PointTrain, ResumeContinuesExactlyWhereTheRunStopped) {
  ScratchDir dir;
  models::TrainRequest full = toy_request(dir, "full.safetensors");
  train_points(full, kTiny);
  models::TrainRequest part = full;
  part.out_path = dir.file("part.safetensors");
  part.stop_after = 1;
  EXPECT_EQ(train_points(part, kTiny).epochs.size(), 1u);
  models::TrainRequest rest = part;
  rest.stop_after.reset();
  rest.resume_path = train::last_checkpoint_path(part.out_path);
  const train::TrainSummary s = train_points(rest, kTiny);
  ASSERT_EQ(s.epochs.size(), 2u);  // epoch 1 from the metrics file, then epoch 2
  EXPECT_EQ(s.epochs[1].epoch, 2);
  const PointModel a = load_point_model(train::last_checkpoint_path(full.out_path), nullptr, kTiny);
  const PointModel b = load_point_model(train::last_checkpoint_path(part.out_path), nullptr, kTiny);
  for (const auto& [name, t] : a.net->state())
    EXPECT_EQ(t.to_vector<float>(), b.net->state().at(name).to_vector<float>()) << name;
  // A checkpoint of another configuration is refused.
  models::TrainRequest other = rest;
  other.options["points"] = int64_t{32};
  EXPECT_THROW(train_points(other, kTiny), Error);
}

TEST(PointModelFile, RoundTripKeepsWeightsConfigAndMetadata) {
  ScratchDir dir;
  PointModel m;
  m.config = find_point_preset("dgcnn-seg").config;
  m.config.num_classes = 3;
  m.class_names = {"1", "2", "3"};
  m.preset = "dgcnn-seg";
  m.info.seed = 42;
  manual_seed(1);
  m.net = kTiny(m.config);
  save_point_model(dir.file("m.safetensors"), m, {{"epoch", "7"}});
  const PointModel back = load_point_model(dir.file("m.safetensors"), nullptr, kTiny);
  EXPECT_EQ(to_json(back.config), to_json(m.config));
  EXPECT_EQ(back.class_names, m.class_names);
  EXPECT_EQ(back.preset, "dgcnn-seg");
  EXPECT_EQ(back.info.seed, 42u);
  EXPECT_EQ(back.info.extra.at("epoch"), "7");
  EXPECT_EQ(io::read_checkpoint_info(dir.file("m.safetensors")).architecture, "dgcnn");
  for (const auto& [name, t] : m.net->state())
    EXPECT_EQ(t.to_vector<float>(), back.net->state().at(name).to_vector<float>()) << name;

  // Not a point model: a MeshCNN checkpoint, or metadata that disagrees with itself.
  const std::string meshcnn = std::string(GEOGRAD_REPO_DATA) + "/models/shrec_16.safetensors";
  geograd::testing::expect_io_error([&] { load_point_model(meshcnn, nullptr, kTiny); }, {"shrec_16", "meshcnn"});
  PointModel wrong = std::move(m);
  wrong.class_names = {"only"};
  save_point_model(dir.file("w.safetensors"), wrong);
  geograd::testing::expect_io_error([&] { load_point_model(dir.file("w.safetensors"), nullptr, kTiny); },
                                    {"w.safetensors", "1 class names for 3 classes"});
}

TEST(PointTrain, SegmentationRunsOnHumanSegMini) {
  ScratchDir dir;
  const models::TrainRequest r = human_seg_mini_request(dir, "pointnet-seg", 1, 256);
  const train::TrainSummary s = train_points(r, kTiny);
  const auto& t = s.last().test;
  ASSERT_TRUE(t.count("miou") && t.count("accuracy"));
  EXPECT_GT(t.at("miou"), 0);
  EXPECT_LE(t.at("miou"), 1);
  PointModel m = load_point_model(r.out_path, nullptr, kTiny);
  EXPECT_EQ(m.class_names.size(), 8u);
  const CloudSegmentation seg = segment_file(m, r.data_dir + "/test/shrec__1.obj");
  ASSERT_EQ(seg.labels.size(), 256u);
  ASSERT_EQ(seg.points.size(), 3u * 256);
  // Points come back in the mesh's own coordinates: on its bounding box, not the unit sphere's.
  const io::TriangleSoup mesh = io::read_mesh(r.data_dir + "/test/shrec__1.obj");
  double lo = 1e30, hi = -1e30;
  for (size_t i = 1; i < mesh.vertices.size(); i += 3) {
    lo = std::min(lo, mesh.vertices[i]);
    hi = std::max(hi, mesh.vertices[i]);
  }
  for (size_t i = 1; i < seg.points.size(); i += 3) {
    EXPECT_GE(seg.points[i], lo - 1e-4);
    EXPECT_LE(seg.points[i], hi + 1e-4);
  }
}

namespace {
// The tiny network with two spies: a BatchNorm whose momentum each training
// forward records, and an unused set-abstraction MLP (no gradient reaches it, so
// it keeps the weights the recipe initialised).
class RecipeSpy : public geograd::testing::TinyPointNetwork {
 public:
  RecipeSpy(const PointModelConfig& c, std::vector<double>* momenta) : TinyPointNetwork(c), momenta_(momenta) {
    bn = register_module("bn", std::make_shared<nn::BatchNorm>(4));
    sa = register_module("sa", std::make_shared<models::pointnet::GroupMlp>(
                                   models::pointnet::GroupScale{0.2, 8, {32, 32}}, 29, false));
  }
  Tensor forward(const PointBatch& batch) override {
    if (is_training()) momenta_->push_back(bn->options.momentum.value_or(-1));
    return TinyPointNetwork::forward(batch);
  }
  std::shared_ptr<nn::BatchNorm> bn;
  std::shared_ptr<models::pointnet::GroupMlp> sa;

 private:
  std::vector<double>* momenta_;
};
}  // namespace

TEST(PointTrain, PointNet2SegmentationRecipeDecaysBatchNormMomentumAndXavierInitialisesSetAbstractions) {
  const PointRecipe r = find_point_preset("pointnet2-seg").recipe;
  EXPECT_EQ(bn_momentum_at(r, 0), 0.1);
  EXPECT_EQ(bn_momentum_at(r, 19), 0.1);
  EXPECT_EQ(bn_momentum_at(r, 20), 0.05);
  EXPECT_EQ(bn_momentum_at(r, 60), 0.0125);
  EXPECT_EQ(bn_momentum_at(r, 80), 0.01);  // floored
  EXPECT_EQ(bn_momentum_at(find_point_preset("dgcnn-seg").recipe, 80), 0.1);

  ScratchDir dir;
  const models::TrainRequest req = human_seg_mini_request(dir, "pointnet2-seg", 21, 64);
  std::vector<double> momenta;
  std::map<std::string, Tensor> sa_state;
  const NetworkBuilder spy = [&](const PointModelConfig& c) -> std::unique_ptr<PointNetwork> {
    return std::make_unique<RecipeSpy>(c, &momenta);
  };
  train_points(req, spy);
  ASSERT_EQ(momenta.size(), 42u);  // 12 meshes in batches of 6, 21 epochs
  for (size_t i = 0; i < 40; ++i) EXPECT_EQ(momenta[i], 0.1) << i;
  EXPECT_EQ(momenta[40], 0.05);
  EXPECT_EQ(momenta[41], 0.05);

  const PointModel trained = load_point_model(req.out_path, nullptr, spy);
  auto& net = dynamic_cast<RecipeSpy&>(*trained.net);
  for (int layer : {0, 3}) {  // Linear, BatchNorm, ReLU, Linear, ...
    const auto linear = net.sa->mlp->at<nn::Linear>(layer);
    const std::vector<float> w = linear->weight.to_vector<float>(), b = linear->bias.to_vector<float>();
    double sq = 0;
    for (float v : w) sq += double(v) * v;
    const double expected = std::sqrt(2.0 / double(linear->in_features + linear->out_features));
    EXPECT_NEAR(std::sqrt(sq / double(w.size())), expected, 0.1 * expected) << layer;
    for (float v : b) EXPECT_EQ(v, 0.0f) << layer;
  }
}
