// Golden tests of whole PointNet and PointNet++ networks against the references'
// form in PyTorch at small widths (tests/golden/make_point_model_goldens.py): one
// training-mode step from the file's weights and input must reproduce the output,
// the loss (with PointNet's weighted orthogonality regulariser), the input's
// gradient where the file has one, every parameter gradient and the BN running
// statistics after the step, in float32 within 1e-4 and float64 within 1e-10
// (max-norm relative, golden_util.h).
#include <gtest/gtest.h>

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

PointNet2Widths pointnet2_widths() {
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

void check_step(mp::PointNetwork& model, const std::string& file_name, DType dtype) {
  const double rtol = dtype == DType::F32 ? 1e-4 : 1e-10;
  const io::TensorFile file = golden::read_golden(file_name);
  const auto& t = file.tensors;
  model.load_state(golden::with_prefix(file, "state."));  // strict
  model.to(dtype);
  model.train();
  const bool input_grad = t.count("grad.input") > 0;
  mp::PointBatch batch;
  batch.xyz = t.at("input").to(dtype);
  if (input_grad) batch.xyz.set_requires_grad();
  const Tensor out = model.forward(batch);
  Tensor loss = sum(out * t.at("R").to(dtype));
  if (model.auxiliary_loss().defined()) loss = loss + model.auxiliary_loss();
  loss.backward();
  golden::expect_close(out, t.at("output"), rtol, "output");
  golden::expect_close(loss, t.at("loss"), rtol, "loss");
  if (input_grad) golden::expect_close(batch.xyz.grad(), t.at("grad.input"), rtol, "grad.input");
  golden::expect_model_matches(model, file, rtol, "grad.", "state_after.", {"input"});
}

class PointNetworkGolden : public ::testing::TestWithParam<DType> {};

}  // namespace

TEST_P(PointNetworkGolden, PointNetClassifier) {
  PointNetOptions o = pointnet_options({16, 32, 64}, {32, 16});
  o.widths.mlp1 = {16, 16};
  o.widths.mlp2 = {16, 32, 64};
  o.widths.head = {32, 16};
  PointNetClassifier model(config("pointnet", "cls", 5, 32), o);
  check_step(model, "pointnet_classifier.safetensors", GetParam());
}

TEST_P(PointNetworkGolden, PointNetSegmenter) {
  PointNetOptions o = pointnet_options({8, 16, 32}, {16, 8});
  o.widths.seg_layers = {8, 16, 16, 32, 64};
  o.widths.seg_head = {32, 32};
  o.widths.seg_tail = {16};
  PointNetSegmenter model(config("pointnet", "seg", 4, 32), o);
  check_step(model, "pointnet_segmenter.safetensors", GetParam());
}

TEST_P(PointNetworkGolden, PointNet2SsgClassifier) {
  PointNet2Classifier model(config("pointnet2_ssg", "cls", 5, 128), pointnet2_widths());
  check_step(model, "pointnet2_classifier.safetensors", GetParam());
}

TEST_P(PointNetworkGolden, PointNet2SsgSegmenter) {
  PointNet2Segmenter model(config("pointnet2_ssg", "seg", 4, 128), pointnet2_widths());
  check_step(model, "pointnet2_segmenter.safetensors", GetParam());
}

INSTANTIATE_TEST_SUITE_P(PyTorch, PointNetworkGolden, ::testing::Values(DType::F32, DType::F64),
                         [](const auto& info) { return std::string(dtype_name(info.param)); });
