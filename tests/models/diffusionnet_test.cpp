// DiffusionNet: the composite layers and the whole network against finite
// differences (in the input and every parameter, at each read-out), the time
// projection, the read-outs' definitions, the config and presets, and training,
// resuming and evaluating through the family on the shipped mini datasets (the
// golden test against the reference is tests/golden/diffusionnet_golden_test.cpp).
#include <gtest/gtest.h>

#include "geograd/autograd/gradcheck.h"
#include "geograd/core/error.h"
#include "geograd/core/random.h"
#include "geograd/models/diffusionnet/config.h"
#include "geograd/models/diffusionnet/data.h"
#include "geograd/models/diffusionnet/model_file.h"
#include "geograd/models/diffusionnet/network.h"
#include "geograd/models/family.h"
#include "geograd/ops/ops.h"
#include "geograd/spectral/features.h"
#include "io/io_test_util.h"

using namespace geograd;
namespace dn = geograd::models::diffusionnet;

namespace {

const std::string kShrecMini = std::string(GEOGRAD_REPO_DATA) + "/shrec_16_mini";
const std::string kHumanMini = std::string(GEOGRAD_REPO_DATA) + "/human_seg_mini";

// A real mesh's operators (alien T124, 250 vertices, 16 eigenpairs) in float64.
struct Mesh64 {
  spectral::OperatorTensors ops;
  Tensor faces;
  int64_t V = 0, F = 0;
};
const Mesh64& mesh64() {
  static const Mesh64 m = [] {
    io::TriangleSoup soup = spectral::unit_radius(io::read_mesh(kShrecMini + "/alien/test/T124.obj"));
    spectral::OperatorOptions o;
    o.eigenpairs = 16;
    Mesh64 out;
    out.ops = spectral::operator_tensors(spectral::compute_operators(soup, o), DType::F64);
    out.faces = Tensor::from_vector(soup.faces, Shape{static_cast<int64_t>(soup.faces.size())});
    out.V = soup.num_vertices(), out.F = soup.num_faces();
    return out;
  }();
  return m;
}

dn::NetworkConfig small(dn::Readout readout, bool rotations = true) {
  dn::NetworkConfig c;
  c.in_channels = 3, c.out_channels = 2, c.width = 4, c.blocks = 2, c.dropout = false;
  c.gradient_rotations = rotations, c.readout = readout;
  return c;
}

// Random weights and diffusion times away from the clamp, in float64.
std::unique_ptr<dn::DiffusionNet> net64(const dn::NetworkConfig& c) {
  manual_seed(3);
  auto net = std::make_unique<dn::DiffusionNet>(c);
  net->to(DType::F64);
  for (const auto& block : net->blocks) block->diffusion->diffusion_time.copy_from(Tensor::uniform({c.width}, 0.01, 0.1, DType::F64));
  return net;
}

// Gradcheck of the network's output in x and in every parameter (perturbed in place).
void expect_network_gradients(const dn::NetworkConfig& c) {
  auto net = net64(c);
  std::vector<Tensor> inputs = net->parameters();
  inputs.push_back(Tensor::uniform({mesh64().V, 3}, -1, 1, DType::F64).set_requires_grad());
  GradcheckOptions o;
  o.atol = 1e-5, o.rtol = 1e-4;
  const GradcheckResult r = gradcheck(
      [&](const std::vector<Tensor>& in) { return net->forward(in.back(), mesh64().ops, mesh64().faces); }, inputs, o);
  EXPECT_TRUE(r.ok) << dn::readout_name(c.readout) << ": " << r.message;
}

// A short run of `preset` on `data`, written into `dir`.
models::TrainRequest short_run(const std::string& preset, const std::string& data, const geograd::testing::ScratchDir& dir,
                               int epochs) {
  models::TrainRequest req;
  req.preset = preset;
  req.data_dir = data;
  req.out_path = dir.file("model.safetensors");
  req.epochs = epochs;
  req.quiet = true;
  req.options["op-cache"] = dir.file("ops");
  return req;
}

}  // namespace

TEST(DiffusionNetLayers, GradientFeaturesMatchFiniteDifferences) {
  for (bool rotations : {true, false}) {
    manual_seed(5);
    dn::SpatialGradientFeatures layer(3, rotations);
    layer.to(DType::F64);
    std::vector<Tensor> inputs = layer.parameters();
    inputs.push_back(Tensor::uniform({7, 3}, -1, 1, DType::F64).set_requires_grad());
    inputs.push_back(Tensor::uniform({7, 3}, -1, 1, DType::F64).set_requires_grad());
    const GradcheckResult r = gradcheck(
        [&](const std::vector<Tensor>& in) { return layer.forward(in[in.size() - 2], in.back()); }, inputs);
    EXPECT_TRUE(r.ok) << "rotations " << rotations << ": " << r.message;
  }
}

TEST(DiffusionNetLayers, GradientFeaturesDoNotDependOnTheTangentBasis) {
  // Turning every tangent frame by the same angle rotates each gradient (gx, gy)
  // and leaves Re(conj(z) A z) unchanged: A is complex-linear.
  manual_seed(6);
  dn::SpatialGradientFeatures layer(4, true);
  const Tensor gx = Tensor::uniform({5, 4}, -1, 1), gy = Tensor::uniform({5, 4}, -1, 1);
  const double c = std::cos(0.7), s = std::sin(0.7);
  const Tensor rx = gx * c - gy * s, ry = gx * s + gy * c;
  const std::vector<float> a = layer.forward(gx, gy).to_vector<float>(), b = layer.forward(rx, ry).to_vector<float>();
  for (size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-5);
}

TEST(DiffusionNetNetwork, MatchesFiniteDifferencesAtEveryReadout) {
  expect_network_gradients(small(dn::Readout::Vertices));
  expect_network_gradients(small(dn::Readout::Faces, false));
  expect_network_gradients(small(dn::Readout::GlobalMean));
}

TEST(DiffusionNetNetwork, ReadoutsAreMeansOfTheVertexOutputs) {
  dn::NetworkConfig c = small(dn::Readout::Vertices);
  auto per_vertex = net64(c);
  c.readout = dn::Readout::Faces;
  auto per_face = net64(c);
  c.readout = dn::Readout::GlobalMean;
  auto global = net64(c);
  const Tensor x = Tensor::uniform({mesh64().V, 3}, -1, 1, DType::F64);
  const std::vector<double> v = per_vertex->forward(x, mesh64().ops).to_vector<double>();
  const std::vector<double> f = per_face->forward(x, mesh64().ops, mesh64().faces).to_vector<double>();
  const std::vector<double> g = global->forward(x, mesh64().ops).to_vector<double>();
  const std::vector<int32_t> faces = mesh64().faces.to_vector<int32_t>();
  const std::vector<double> mass = mesh64().ops.basis.mass.to_vector<double>();
  ASSERT_EQ(f.size(), static_cast<size_t>(2 * mesh64().F));
  for (int64_t k = 0; k < 2; ++k) {
    for (int64_t t = 0; t < mesh64().F; ++t)
      EXPECT_NEAR(f[2 * t + k], (v[2 * faces[3 * t] + k] + v[2 * faces[3 * t + 1] + k] + v[2 * faces[3 * t + 2] + k]) / 3,
                  1e-12);
    double weighted = 0, total = 0;
    for (int64_t i = 0; i < mesh64().V; ++i) weighted += mass[i] * v[2 * i + k], total += mass[i];
    EXPECT_NEAR(g[k], weighted / total, 1e-12);
  }
}

TEST(DiffusionNetNetwork, DiffusionTimesAreProjectedAboveZero) {
  auto net = net64(small(dn::Readout::Vertices));
  Tensor& t = net->blocks[0]->diffusion->diffusion_time;
  t.copy_from(Tensor::from_vector<double>({-1, 0, 1e-9, 0.5}, Shape{4}));
  net->forward(Tensor::uniform({mesh64().V, 3}, -1, 1, DType::F64), mesh64().ops);
  EXPECT_EQ(t.to_vector<double>(), (std::vector<double>{1e-8, 1e-8, 1e-8, 0.5}));
}

TEST(DiffusionNetNetwork, RefusesAnInputOfTheWrongSize) {
  auto net = net64(small(dn::Readout::Faces));
  EXPECT_THROW(net->forward(Tensor::zeros({mesh64().V - 1, 3}, DType::F64), mesh64().ops, mesh64().faces), ShapeError);
  EXPECT_THROW(net->forward(Tensor::zeros({mesh64().V, 3}, DType::F64), mesh64().ops), ShapeError);  // no faces
}

TEST(DiffusionNetConfig, RoundTripsThroughJsonAndRefusesNonsense) {
  dn::ModelConfig c = dn::find_preset("diffusionnet_human_seg").config;
  c.input = dn::Input::Xyz;
  c.net.in_channels = 3, c.net.out_channels = 8;
  EXPECT_EQ(dn::to_json(dn::config_from_json(dn::to_json(c))), dn::to_json(c));
  std::string bad = dn::to_json(c);
  bad.replace(bad.find("\"in_channels\":3"), 15, "\"in_channels\":4");
  EXPECT_THROW(dn::config_from_json(bad), Error);
  EXPECT_THROW(dn::config_from_json("{}"), Error);
  try {
    dn::find_preset("diffusionnet");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("diffusionnet_shrec_16, diffusionnet_human_seg"), std::string::npos) << e.what();
  }
}

TEST(DiffusionNetData, RotatesXyzOnlyWhenAsked) {
  geograd::testing::ScratchDir dir;
  dn::LoadOptions o;
  o.config.input = dn::Input::Xyz;
  o.config.eigenpairs = 16;
  o.cache_dir = dir.file("ops");
  const dn::MeshExample first = dn::load_mesh(kShrecMini + "/alien/test/T124.obj", o);
  EXPECT_FALSE(first.cached);
  const dn::MeshExample again = dn::load_mesh(kShrecMini + "/alien/test/T124.obj", o);
  EXPECT_TRUE(again.cached);
  EXPECT_EQ(dn::input_features(first, o.config).to_vector<float>(), first.xyz.to_vector<float>());
  Rng rng(1);
  const std::vector<float> p = first.xyz.to_vector<float>(), q = dn::input_features(first, o.config, &rng).to_vector<float>();
  double moved = 0;
  for (size_t i = 0; i < p.size(); i += 3) {
    EXPECT_NEAR(std::hypot(p[i], p[i + 1], p[i + 2]), std::hypot(q[i], q[i + 1], q[i + 2]), 1e-5);  // a rotation
    moved = std::max(moved, std::abs(double(p[i]) - q[i]));
  }
  EXPECT_GT(moved, 1e-2);
}

TEST(DiffusionNetData, SegmentationLabelsEveryFace) {
  geograd::testing::ScratchDir dir;
  dn::LoadOptions o;
  o.config.task = models::Task::Segmentation;
  o.cache_dir = dir.file("ops");
  const models::Dataset listing = models::list_segmentation(kHumanMini, "test");
  ASSERT_FALSE(listing.samples.empty());
  const models::Sample& s = listing.samples[0];
  const dn::MeshExample ex = dn::load_labelled_mesh(s.path, s.seg_path, listing.label_offset, listing.num_classes(), o);
  EXPECT_EQ(ex.face_labels.size() * 3, ex.faces.size());
  EXPECT_EQ(ex.hks.shape(), (Shape{static_cast<int64_t>(ex.vertices.size() / 3), 16}));
  for (int32_t l : ex.face_labels) EXPECT_TRUE(l >= 0 && l < listing.num_classes());
}

TEST(DiffusionNetFamily, TrainsResumesAndEvaluatesAClassifier) {
  geograd::testing::ScratchDir dir;
  models::TrainRequest req = short_run("diffusionnet_shrec_16", kShrecMini, dir, 2);
  req.stop_after = 1;
  const train::TrainSummary first = models::train_model(req);
  ASSERT_EQ(first.epochs.size(), 1u);
  req.stop_after.reset();
  req.resume_path = train::last_checkpoint_path(req.out_path);
  const train::TrainSummary resumed = models::train_model(req);
  ASSERT_EQ(resumed.epochs.size(), 2u);
  EXPECT_GT(resumed.best_accuracy, 1.0 / 6) << "6 classes: better than chance after 2 epochs";
  const auto model = models::load_model(req.out_path);
  EXPECT_EQ(model->task(), models::Task::Classification);
  models::EvalRequest eval;
  eval.data_dir = kShrecMini;
  eval.cache_dir = dir.file("ops");
  const models::Evaluation e = model->evaluate(eval);
  ASSERT_FALSE(e.metrics.empty());
  EXPECT_EQ(e.metrics[0].key, "accuracy");
  EXPECT_NEAR(e.metrics[0].value, resumed.best_accuracy, 1e-12);
  EXPECT_EQ(model->classify({kShrecMini + "/alien/test"}).size(), 4u);
  EXPECT_THROW(model->segment(kShrecMini + "/alien/test/T124.obj"), Error);
}

TEST(DiffusionNetFamily, TrainsASegmenterWithFaceAccuracy) {
  geograd::testing::ScratchDir dir;
  models::TrainRequest req = short_run("diffusionnet_human_seg", kHumanMini, dir, 1);
  req.options["input"] = std::string("xyz");
  const train::TrainSummary s = models::train_model(req);
  ASSERT_EQ(s.epochs.size(), 1u);
  EXPECT_TRUE(s.last().test.count("face_accuracy"));
  const auto model = models::load_model(req.out_path);
  const models::Segmentation seg = model->segment(models::list_segmentation(kHumanMini, "test").samples[0].path);
  EXPECT_EQ(seg.face_labels.size() * 3, seg.faces.size());
}
