#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "geograd/autograd/grad_mode.h"
#include "geograd/core/random.h"
#include "geograd/models/meshcnn/evaluate.h"
#include "geograd/models/meshcnn/inference.h"
#include "geograd/models/meshcnn/model_file.h"
#include "geograd/models/meshcnn/train.h"
#include "geograd/ops/ops.h"
#include "mesh/mesh_fixtures.h"

using namespace geograd;
using namespace geograd::models::meshcnn;

namespace {
const std::string kShrec = std::string(GEOGRAD_REPO_DATA) + "/shrec_16_mini";
const std::string kHuman = std::string(GEOGRAD_REPO_DATA) + "/human_seg_mini";
const std::string kOut = std::string(GEOGRAD_BINARY_DIR) + "/models_test";

NetConfig small_classifier(int64_t nclasses) {
  NetConfig c = find_preset("shrec_16").net;
  c.ncf = {16, 32};
  c.pool_res = {600, 450};
  c.num_groups = 4;
  c.nclasses = nclasses;
  return c;
}

std::vector<std::string> first_meshes(const models::Dataset& d, size_t n) {
  std::vector<std::string> p;
  for (size_t i = 0; i < n && i < d.samples.size(); ++i) p.push_back(d.samples[i].path);
  return p;
}

// The first n shipped SHREC training meshes, the small classifier and their statistics.
struct FewMeshes {
  models::Dataset listing;
  NetConfig net;
  mesh::FeatureStats stats;
};
FewMeshes few_shrec_meshes(size_t n) {
  FewMeshes f{models::list_classification(kShrec, "train"), small_classifier(6), {}};
  f.listing.samples.resize(n);
  f.stats = mesh::compute_feature_stats(first_meshes(f.listing, n), f.net.ninput_edges);
  return f;
}
}  // namespace

TEST(MeshCnnConfig, PresetsRoundTripThroughJson) {
  for (const Preset& p : presets()) {
    NetConfig c = p.net;
    c.nclasses = 5;
    EXPECT_EQ(to_json(net_config_from_json(to_json(c))), to_json(c)) << p.name;
  }
  EXPECT_THROW(find_preset("nope"), Error);
  EXPECT_THROW(net_config_from_json("{\"task\": \"classification\"}"), Error);
  EXPECT_THROW(net_config_from_json("not json"), Error);
}

TEST(MeshCnnConfig, TheUNetRecordsInstanceNorm) {
  NetConfig unet = find_preset("human_seg").net;
  unet.nclasses = 8;
  const std::string json = to_json(unet);
  EXPECT_TRUE(json.find("\"norm\":\"instance\"") != std::string::npos) << json;
  // Checkpoints from before recorded the classifier's default, which a U-Net never used.
  std::string legacy = json;
  legacy.replace(legacy.find("instance"), 8, "group");
  EXPECT_EQ(net_config_from_json(legacy).norm, NormKind::Instance);
  std::string batch = json;
  batch.replace(batch.find("instance"), 8, "batch");
  geograd::testing::expect_error<Error>([&] { net_config_from_json(batch); }, {"a U-Net's norm is instance, not 'batch'"});
  std::string weird = json;
  weird.replace(weird.find("instance"), 8, "weird");
  geograd::testing::expect_error<Error>([&] { net_config_from_json(weird); }, {"unknown norm 'weird'"});
  NetConfig cls = find_preset("shrec_16").net;
  cls.nclasses = 30;
  std::string inst = to_json(cls);
  inst.replace(inst.find("\"group\""), 7, "\"instance\"");
  geograd::testing::expect_error<Error>([&] { net_config_from_json(inst); }, {"a classifier's norm is group, batch or none"});
}

// The presets are the reference's scripts/*/train.sh: only SHREC's script sets
// --niter_decay 100; the others keep the default 500, so a preset trains what the
// script would.
TEST(MeshCnnConfig, PresetsFollowTheReferenceTrainScripts) {
  struct Want {
    const char* name;
    int batch;
    double lr, flip, slide;
    int niter_decay;
    int64_t ninput;
    std::vector<int64_t> pool_res;
  };
  const std::vector<Want> wants = {
      {"shrec_16", 16, 2e-4, 0.2, 0.2, 100, 750, {600, 450, 300, 180}},
      {"cubes", 16, 2e-4, 0.2, 0.2, 500, 750, {600, 450, 300, 210}},
      {"human_seg", 12, 1e-3, 0.0, 0.2, 500, 2280, {1800, 1350, 600}},
      {"coseg_aliens", 12, 1e-3, 0.0, 0.2, 500, 2280, {1800, 1350, 600}},
      {"coseg_vases", 12, 1e-3, 0.0, 0.0, 500, 1500, {1050, 600, 300}},
      {"coseg_chairs", 12, 1e-3, 0.0, 0.0, 500, 1500, {1050, 600, 300}},
  };
  ASSERT_EQ(presets().size(), wants.size());
  for (const Want& w : wants) {
    const Preset& p = find_preset(w.name);
    EXPECT_EQ(p.recipe.batch_size, w.batch) << w.name;
    EXPECT_EQ(p.recipe.lr, w.lr) << w.name;
    EXPECT_EQ(p.recipe.augment.flip_edges, w.flip) << w.name;
    EXPECT_EQ(p.recipe.augment.slide_verts, w.slide) << w.name;
    EXPECT_EQ(p.recipe.num_aug, 20) << w.name;
    EXPECT_EQ(p.recipe.niter, 100) << w.name;
    EXPECT_EQ(p.recipe.niter_decay, w.niter_decay) << w.name;
    EXPECT_EQ(p.net.ninput_edges, w.ninput) << w.name;
    EXPECT_EQ(p.net.pool_res, w.pool_res) << w.name;
    const bool seg = p.net.task == models::Task::Segmentation;
    EXPECT_EQ(p.net.ncf, seg ? std::vector<int64_t>({32, 64, 128, 256}) : std::vector<int64_t>({64, 128, 256, 256}))
        << w.name;
    EXPECT_EQ(p.net.resblocks, seg ? 3 : 1) << w.name;
  }
}

TEST(MeshCnnClassifier, ForwardShapeAndEveryParameterGetsAGradient) {
  const models::Dataset d = models::list_classification(kShrec, "train");
  NetConfig c = small_classifier(d.num_classes());
  const mesh::FeatureStats stats = mesh::compute_feature_stats(first_meshes(d, 8), c.ninput_edges);
  manual_seed(1);
  MeshClassifier net(c);
  std::vector<MeshInput> inputs;
  for (const std::string& p : first_meshes(d, 3)) inputs.push_back(prepare_input(p, c, stats));
  const MeshBatch batch = make_batch({&inputs[0], &inputs[1], &inputs[2]}, c.ninput_edges);
  net.train();
  const Tensor logits = net.forward(batch.x, batch.meshes);
  ASSERT_EQ(logits.shape(), (Shape{3, d.num_classes()}));
  sum(square(logits)).backward();
  for (const auto& [name, p] : net.named_parameters()) {
    ASSERT_TRUE(p.grad().defined()) << name;
    double s = 0;
    for (float g : p.grad().to_vector<float>()) s += std::abs(g);
    EXPECT_GT(s, 0.0) << name;
  }
}

TEST(MeshCnnModelFile, SaveLoadGivesTheSamePredictions) {
  std::filesystem::create_directories(kOut);
  const models::Dataset d = models::list_classification(kShrec, "test");
  MeshModel model;
  NetConfig c = small_classifier(d.num_classes());
  model.stats = mesh::compute_feature_stats(first_meshes(d, 4), c.ninput_edges);
  model.class_names = d.classes;
  manual_seed(2);
  model.net = make_network(c);
  const std::string path = kOut + "/roundtrip.safetensors";
  save_model(path, model);
  MeshModel loaded = load_model(path);
  const std::vector<std::string> files = first_meshes(d, 2);
  const auto a = classify(model, files), b = classify(loaded, files);
  for (size_t i = 0; i < files.size(); ++i) EXPECT_EQ(a[i].probabilities, b[i].probabilities);
  EXPECT_EQ(loaded.class_names, d.classes);
  // A file that is not a MeshCNN checkpoint is refused with its name.
  try {
    load_model(kShrec + "/alien/test/T106.obj");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("T106.obj"), std::string::npos) << e.what();
  }
}

TEST(MeshCnnSegmenter, OutputsOneRowPerPaddedEdge) {
  const models::Dataset d = models::list_segmentation(kHuman, "test");
  NetConfig c = find_preset("human_seg").net;
  c.ncf = {8, 16, 16, 16};
  c.resblocks = 1;
  c.nclasses = d.num_classes();
  const mesh::FeatureStats stats = mesh::compute_feature_stats(first_meshes(d, 2), c.ninput_edges);
  manual_seed(3);
  MeshSegmenter net(c);
  MeshInput in = prepare_input(d.samples[0].path, c, stats);
  const MeshBatch batch = make_batch({&in}, c.ninput_edges);
  const Tensor out = net.forward(batch.x, batch.meshes);
  EXPECT_EQ(out.shape(), (Shape{1, c.ninput_edges, c.nclasses}));
  sum(square(out)).backward();
  for (const auto& [name, p] : net.named_parameters()) EXPECT_TRUE(p.grad().defined()) << name;
}

TEST(MeshCnnMetrics, FaceLabelsFromEdges) {
  // Two faces: edges (0, 1, 2) and (2, 3, 4).
  const std::vector<int32_t> fe = {0, 1, 2, 2, 3, 4};
  EXPECT_EQ(face_truth({1, 1, 0, 2, 3}, fe), (std::vector<int32_t>{1, 0}));  // majority; all different -> smallest
  const std::vector<float> probs = {0.9f, 0.1f, 0.2f, 0.8f, 0.3f, 0.7f, 0.6f, 0.4f, 0.0f, 1.0f};  // E x 2
  EXPECT_EQ(face_predictions(probs.data(), 2, fe), (std::vector<int32_t>{1, 1}));
}

namespace {
models::TrainRequest small_run(const std::string& out, int epochs) {
  models::TrainRequest req;
  req.preset = "shrec_16";
  req.data_dir = kShrec;
  req.out_path = out;
  req.epochs = epochs;
  req.options["ncf"] = std::vector<int64_t>{16, 32};
  req.options["pool-res"] = std::vector<int64_t>{600, 450};
  req.batch_size = 8;
  req.lr = 3e-3;
  req.options["num-aug"] = int64_t{4};
  req.seed = 7;
  req.quiet = true;
  return req;
}

bool same_weights(const std::string& a_path, const std::string& b_path) {
  const MeshModel a = load_model(train::last_checkpoint_path(a_path));
  const MeshModel b = load_model(train::last_checkpoint_path(b_path));
  for (const auto& [name, t] : a.net->state())
    if (std::memcmp(t.raw_data(), b.net->state().at(name).raw_data(), t.nbytes()) != 0) return false;
  return true;
}
}  // namespace

TEST(MeshCnnTraining, LearnsTheShippedSubset) {
  // A small network (a few seconds of training) on the shipped 6-class subset
  // must clearly beat chance (1/6); a broken network stays there. Checkpoint,
  // metrics and curves appear beside the output, and evaluating the best
  // checkpoint reproduces its reported accuracy. (Full-size accuracy is measured
  // by scripts/, see docs/results.md.)
  std::filesystem::create_directories(kOut);
  const models::TrainRequest req = small_run(kOut + "/mini.safetensors", 12);
  const train::TrainSummary s = train_meshcnn(req);
  ASSERT_EQ(s.epochs.size(), 12u);
  EXPECT_LT(s.last().loss, 0.75 * s.epochs.front().loss);
  EXPECT_GT(s.last().train_accuracy, 0.35);
  EXPECT_GT(s.best_accuracy, 0.25);
  for (const std::string& p : {req.out_path, train::last_checkpoint_path(req.out_path),
                               train::metrics_path(req.out_path), train::curves_path(req.out_path)})
    EXPECT_TRUE(std::filesystem::exists(p)) << p;
  MeshModel best = load_model(req.out_path);
  const MeshSplit test(models::list_classification(kShrec, "test"), best.net->config(), best.stats);
  const EvalResult r = evaluate(*best.net, test, 16);
  EXPECT_DOUBLE_EQ(r.accuracy, s.best_accuracy);
  // Per file: the truth of each mesh, and the predictions add up to the accuracy.
  ASSERT_EQ(static_cast<int64_t>(r.files.size()), test.size());
  int64_t right = 0;
  for (int64_t i = 0; i < test.size(); ++i) {
    EXPECT_EQ(r.files[i].path, test[i].path);
    EXPECT_EQ(r.files[i].truth, test[i].label);
    ASSERT_GE(r.files[i].predicted, 0);
    right += r.files[i].predicted == r.files[i].truth;
  }
  EXPECT_DOUBLE_EQ(static_cast<double>(right) / static_cast<double>(test.size()), r.accuracy);
}

TEST(MeshCnnTraining, SegmentationLearnsTheShippedSubset) {
  // A small U-Net on the 12 + 4 shipped human meshes, with widths no group norm
  // could take (the U-Net's norm is instance norm) and exact features: the loss
  // falls, the checkpoint records what it is (the feature mode with statistics in
  // that mode), and evaluating the best checkpoint reproduces its accuracy.
  std::filesystem::create_directories(kOut);
  models::TrainRequest req;
  req.preset = "human_seg";
  req.data_dir = kHuman;
  req.out_path = kOut + "/unet.safetensors";
  req.epochs = 10;
  req.batch_size = 4;
  req.lr = 3e-3;
  req.options["ncf"] = std::vector<int64_t>{8, 12, 20};
  req.options["pool-res"] = std::vector<int64_t>{1800, 1350};
  req.options["resblocks"] = int64_t{1};
  req.options["num-aug"] = int64_t{2};
  req.seed = 3;
  req.options["features"] = std::string("exact");
  req.quiet = true;
  const train::TrainSummary s = train_meshcnn(req);
  ASSERT_EQ(s.epochs.size(), 10u);
  EXPECT_LT(s.last().loss, 0.85 * s.epochs.front().loss);
  EXPECT_GT(s.best_accuracy, 0.35);  // soft edge accuracy; 8 parts (0.24 after the first epoch)
  MeshModel best = load_model(req.out_path);
  EXPECT_EQ(best.net->config().norm, NormKind::Instance);
  EXPECT_EQ(best.net->config().ncf, (std::vector<int64_t>{8, 12, 20}));
  EXPECT_EQ(best.net->config().feature_mode, mesh::FeatureMode::Exact);
  const models::Dataset train_list = models::list_segmentation(kHuman, "train");
  const mesh::FeatureStats parity = mesh::compute_feature_stats(first_meshes(train_list, 12), 2280);
  EXPECT_GT(std::abs(best.stats.mean[0] - parity.mean[0]), 0.05);  // the dihedral angle, flattened by parity's epsilon
  const MeshSplit test(list_split(best.net->config(), kHuman, "test", kOut), best.net->config(), best.stats);
  const EvalResult r = evaluate(*best.net, test, 12);
  EXPECT_TRUE(r.has_soft);
  EXPECT_DOUBLE_EQ(r.accuracy, s.best_accuracy);
  // The split's soft and face accuracies are the means of the meshes' own.
  ASSERT_EQ(r.files.size(), 4u);
  double soft = 0, face = 0;
  for (const models::FileScore& f : r.files) soft += f.accuracy, face += f.face_accuracy;
  EXPECT_NEAR(soft / 4, r.soft_accuracy, 1e-12);
  EXPECT_NEAR(face / 4, r.face_accuracy, 1e-12);
  EXPECT_NE(r.files[0].accuracy, r.files[1].accuracy);  // the meshes' own, not copies of the mean
}

TEST(MeshCnnTraining, DecayEpochsSplitTheSchedule) {
  // The reference's 'lambda' policy with niter = epochs - decay: the lr holds for
  // niter - 1 epochs, then falls by 1 / (niter_decay + 1) per epoch to 0 in the last.
  std::filesystem::create_directories(kOut);
  models::TrainRequest req = small_run(kOut + "/decay.safetensors", 5);
  req.options["decay-epochs"] = int64_t{3};
  const train::TrainSummary s = train_meshcnn(req);
  ASSERT_EQ(s.epochs.size(), 5u);
  const double lr = *req.lr;
  const double factor[] = {1.0, 0.75, 0.5, 0.25, 0.0};
  for (int e = 0; e < 5; ++e) EXPECT_DOUBLE_EQ(s.epochs[e].lr, factor[e] * lr) << "epoch " << e + 1;
  req.options["decay-epochs"] = int64_t{5};
  EXPECT_THROW(train_meshcnn(req), Error);
}

TEST(MeshCnnTraining, AugmentationFlagsOverrideThePreset) {
  // With flips and slides off, every cached variant is the clean mesh: four
  // variants train exactly as one. With the preset's (0.2, 0.2) they differ.
  std::filesystem::create_directories(kOut);
  models::TrainRequest one = small_run(kOut + "/aug_one.safetensors", 2);
  one.options["num-aug"] = int64_t{1};
  train_meshcnn(one);
  models::TrainRequest off = small_run(kOut + "/aug_off.safetensors", 2);
  off.options["flip-edges"] = 0.0;
  off.options["slide-verts"] = 0.0;
  train_meshcnn(off);
  models::TrainRequest preset = small_run(kOut + "/aug_preset.safetensors", 2);
  train_meshcnn(preset);
  EXPECT_TRUE(same_weights(one.out_path, off.out_path));
  EXPECT_FALSE(same_weights(one.out_path, preset.out_path));
  off.options["slide-verts"] = 1.5;
  EXPECT_THROW(train_meshcnn(off), Error);
}

TEST(MeshCnnTraining, ResumeContinuesBitForBit) {
  std::filesystem::create_directories(kOut);
  train_meshcnn(small_run(kOut + "/straight.safetensors", 4));
  models::TrainRequest first = small_run(kOut + "/halves.safetensors", 4);
  first.stop_after = 2;
  train_meshcnn(first);
  models::TrainRequest second = small_run(kOut + "/halves.safetensors", 4);
  second.resume_path = train::last_checkpoint_path(second.out_path);
  const train::TrainSummary rest = train_meshcnn(second);
  ASSERT_EQ(rest.epochs.size(), 4u);  // the two resumed from the metrics file, then epochs 3 and 4
  EXPECT_EQ(rest.epochs[2].epoch, 3);
  EXPECT_TRUE(same_weights(kOut + "/straight.safetensors", second.out_path));
}

// A mesh repaired while preparing (a third face on an edge dropped, as the
// reference drops it) is counted and quoted in the split's one-line summary.
TEST(MeshCnnData, RepairSummaryCountsAndQuotesTheRepairedMeshes) {
  auto [few, net, stats] = few_shrec_meshes(4);
  EXPECT_EQ(MeshSplit(few, net, stats).repair_summary(), "");
  few.samples[2].path = std::string(GEOGRAD_TEST_DATA) + "/mesh/nonmanifold_edge.obj";
  const std::string summary = MeshSplit(few, net, stats).repair_summary();
  EXPECT_NE(summary.find("1 of 4 meshes were repaired"), std::string::npos) << summary;
  EXPECT_NE(summary.find("nonmanifold_edge.obj: dropped 1 face"), std::string::npos) << summary;
}

// A training split takes its statistics from the features it prepares: the
// values compute_feature_stats reads from the files, to the last bit, and the
// inputs a split given those statistics builds.
TEST(MeshCnnData, TrainingSplitStatisticsAreThoseOfItsFiles) {
  const auto [few, net, stats] = few_shrec_meshes(5);
  const MeshSplit own(few, net);
  for (int c = 0; c < mesh::kEdgeFeatureChannels; ++c) {
    EXPECT_EQ(own.stats().mean[c], stats.mean[c]) << c;
    EXPECT_EQ(own.stats().std[c], stats.std[c]) << c;
  }
  EXPECT_EQ(own.stats().meshes, 5);
  EXPECT_EQ(own.stats().ninput_edges, net.ninput_edges);
  const MeshSplit given(few, net, stats);
  for (int64_t i = 0; i < own.size(); ++i) EXPECT_EQ(own[i].clean.features, given[i].clean.features) << i;
}

TEST(MeshCnnData, VariantsBuiltUpFrontAreTheOnesBuiltOnFirstUse) {
  const auto [few, net, stats] = few_shrec_meshes(4);
  TrainRecipe recipe = find_preset("shrec_16").recipe;  // 20 variants: 12 epochs cannot draw them all
  MeshSplit lazy(few, net, stats), upfront(few, net, stats);
  upfront.build_variants(recipe, 7, 1, 12);
  const int64_t built = upfront.variants_built();
  EXPECT_GT(built, 0);
  EXPECT_LT(built, static_cast<int64_t>(few.samples.size()) * (recipe.num_aug - 1)) << "only the variants epochs 1..12 draw";
  int augmented = 0;
  for (int epoch = 1; epoch <= 12; ++epoch)
    for (int64_t i = 0; i < lazy.size(); ++i) {
      const MeshInput& a = lazy.training_variant(i, epoch, recipe, 7, false);
      const MeshInput& b = upfront.training_variant(i, epoch, recipe, 7, false);
      ASSERT_EQ(a.features, b.features) << "mesh " << i << " epoch " << epoch;
      ASSERT_EQ(a.topology.gemm, b.topology.gemm) << "mesh " << i << " epoch " << epoch;
      augmented += &a != &lazy[i].clean;
    }
  EXPECT_GT(augmented, 24) << "most draws should be augmented variants, not the clean mesh";
  EXPECT_EQ(upfront.variants_built(), built) << "a training epoch built a variant the up-front build missed";
  EXPECT_EQ(lazy.variants_built(), built);
}

TEST(MeshCnnData, FreshAugmentationDrawsAnewEachEpochAndRepeatsPerEpoch) {
  const auto [few, net, stats] = few_shrec_meshes(2);
  const TrainRecipe recipe = find_preset("shrec_16").recipe;  // flips and slides
  MeshSplit split(few, net, stats), again(few, net, stats);
  const std::vector<float> one = split.training_variant(0, 1, recipe, 7, true).features;
  const std::vector<float> two = split.training_variant(0, 2, recipe, 7, true).features;
  EXPECT_NE(one, split[0].clean.features);
  EXPECT_NE(one, two);
  EXPECT_EQ(again.training_variant(0, 1, recipe, 7, true).features, one) << "a resumed run draws the same";
  EXPECT_EQ(split.variants_built(), 0) << "fresh draws are not cached";
}
