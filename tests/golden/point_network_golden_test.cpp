// Golden tests of whole PointNet and PointNet++ networks against the references'
// form in PyTorch at small widths (tests/golden/make_point_model_goldens.py): one
// training-mode step from the file's weights and input must reproduce the output,
// the loss (with PointNet's weighted orthogonality regulariser), the input's
// gradient where the file has one, every parameter gradient and the BN running
// statistics after the step, in float64 within 1e-10 (max-norm relative) and in
// float32 within the bounds golden_util.h derives from the float64 step.
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <functional>
#include <memory>

#include "geograd/models/pointnet/pointnet.h"
#include "geograd/models/pointcloud/config_json.h"
#include "geograd/models/pointnet/pointnet2.h"
#include "geograd/ops/elementwise.h"
#include "geograd/ops/reduce.h"
#include "golden/golden_util.h"

using namespace geograd;
using namespace geograd::models::pointnet;
namespace mp = geograd::models::pointcloud;

namespace {

mp::PointModelConfig config(const std::string& architecture, const std::string& task, int classes, int points) {
  mp::PointModelConfig c;
  c.architecture = architecture;
  c.task = mp::parse_task_code(task);
  c.num_classes = classes;
  c.num_points = points;
  c.dropout = 0;  // random: off on both sides
  c.feature_transform = true;
  c.regularizer_weight = 0.001;
  return c;
}

PointNetOptions pointnet_options(std::vector<int64_t> tnet_points, std::vector<int64_t> tnet_fc) {
  PointNetOptions o;
  o.tnet.point_widths = std::move(tnet_points);
  o.tnet.fc_widths = std::move(tnet_fc);
  return o;
}

PointNet2Widths widths2() {
  PointNet2Widths w;
  w.sa1 = {8, 8, 16};
  w.sa2 = {16, 16, 32};
  w.sa3 = {32, 32, 64};
  w.head = {32, 16};
  w.fp3 = {32, 32};
  w.fp2 = {32, 16};
  w.fp1 = {16, 16, 16};
  w.seg_head = {16};
  return w;
}

// One training step of a network from `make` on the file's weights and input.
golden::Step network_step(std::function<std::unique_ptr<mp::PointNetwork>()> make) {
  return [make = std::move(make)](const io::TensorFile& f, DType dt, const golden::Judge& judge) {
    const auto& t = f.tensors;
    const std::unique_ptr<mp::PointNetwork> model = make();
    model->to(dt);
    model->load_state(golden::with_prefix(f, "state."));  // strict
    model->train();
    const bool input_grad = t.count("grad.input") > 0;
    mp::PointBatch batch;
    batch.xyz = t.at("input").to(dt);
    if (input_grad) batch.xyz.set_requires_grad();
    const Tensor out = model->forward(batch);
    Tensor loss = sum(out * t.at("R").to(dt));
    if (model->auxiliary_loss().defined()) loss = loss + model->auxiliary_loss();
    loss.backward();
    golden::expect_close(out, t.at("output"), judge, "output");
    golden::expect_close(loss, t.at("loss"), judge, "loss");
    if (input_grad) golden::expect_close(batch.xyz.grad(), t.at("grad.input"), judge, "grad.input");
    golden::expect_model_matches(*model, f, judge, "grad.", "state_after.", {"input"});
  };
}

void check_step(std::function<std::unique_ptr<mp::PointNetwork>()> make, const std::string& file_name, DType dtype) {
  golden::check_step(golden::read_golden(file_name), dtype, 1e-10, network_step(std::move(make)));
}

std::unique_ptr<mp::PointNetwork> pointnet_classifier() {
  PointNetOptions o = pointnet_options({16, 32, 64}, {32, 16});
  o.widths.mlp1 = {16, 16};
  o.widths.mlp2 = {16, 32, 64};
  o.widths.head = {32, 16};
  return std::make_unique<PointNetClassifier>(config("pointnet", "cls", 5, 32), o);
}

class PointNetworkGolden : public ::testing::TestWithParam<DType> {};

}  // namespace

TEST_P(PointNetworkGolden, PointNetClassifier) {
  check_step(pointnet_classifier, "pointnet_classifier.safetensors", GetParam());
}

TEST_P(PointNetworkGolden, PointNetSegmenter) {
  check_step(
      [] {
        PointNetOptions o = pointnet_options({8, 16, 32}, {16, 8});
        o.widths.seg_layers = {8, 16, 16, 32, 64};
        o.widths.seg_head = {32, 32};
        o.widths.seg_tail = {16};
        return std::make_unique<PointNetSegmenter>(config("pointnet", "seg", 4, 32), o);
      },
      "pointnet_segmenter.safetensors", GetParam());
}

TEST_P(PointNetworkGolden, PointNet2SsgClassifier) {
  check_step([] { return std::make_unique<PointNet2Classifier>(config("pointnet2_ssg", "cls", 5, 128), widths2()); },
             "pointnet2_classifier.safetensors", GetParam());
}

TEST_P(PointNetworkGolden, PointNet2SsgSegmenter) {
  check_step([] { return std::make_unique<PointNet2Segmenter>(config("pointnet2_ssg", "seg", 4, 128), widths2()); },
             "pointnet2_segmenter.safetensors", GetParam());
}

// The float32 bounds still catch a wrong gradient: the float32 run's value of
// the last point MLP's weight gradient off by 1e-2 of its largest entry at one
// element (the golden moved instead, in that run only).
TEST(PointNetworkGoldenBounds, CatchAPerturbedGradient) {
  const golden::Step step = network_step(pointnet_classifier);
  const auto off = [&](const io::TensorFile& file, DType dtype, const golden::Judge& judge) {
    if (dtype == DType::F64) return step(file, dtype, judge);
    io::TensorFile wrong = file;
    Tensor& grad = wrong.tensors.at("grad.mlp2.6.weight");
    std::vector<double> g = grad.to(DType::F64).to_vector<double>();
    double scale = 0;
    for (double v : g) scale = std::max(scale, std::abs(v));
    g[0] += 1e-2 * scale;
    grad = Tensor::from_vector(g, grad.shape());
    step(wrong, dtype, judge);
  };
  const io::TensorFile file = golden::read_golden("pointnet_classifier.safetensors");
  EXPECT_NONFATAL_FAILURE(golden::check_step(file, DType::F32, 1e-10, off), "grad.mlp2.6.weight");
}

INSTANTIATE_TEST_SUITE_P(PyTorch, PointNetworkGolden, ::testing::Values(DType::F32, DType::F64),
                         [](const auto& info) { return std::string(dtype_name(info.param)); });
