// Golden tests of EdgeConv, the DGCNN classifier and segmenter against the reference's
// unfused PyTorch form (tests/golden/make_dgcnn_goldens.py: get_graph_feature +
// Conv2d + BatchNorm2d + LeakyReLU + max, kNN rebuilt on the features of every
// layer, one training-mode step). The torch state_dict is loaded as it is, through
// dgcnn::from_torch_state (4-D conv weights, "convN.1.*" aliases), and geograd must
// reproduce the output, the loss, every gradient and the running statistics: in
// float64 within 1e-9 (max-norm relative) and in float32 within the bounds
// golden_util.h derives from float64. The
// generator chose inputs without near-ties in kNN, max and LeakyReLU.
#include <gtest/gtest.h>

#include <functional>
#include <memory>

#include "geograd/models/dgcnn/networks.h"
#include "geograd/models/pointcloud/config_json.h"
#include "geograd/models/pointcloud/train.h"
#include "geograd/ops/elementwise.h"
#include "geograd/ops/loss.h"
#include "geograd/ops/reduce.h"
#include "geograd/optim/sgd.h"
#include "geograd/points/knn.h"
#include "golden/golden_util.h"

using namespace geograd;
using namespace geograd::models;
namespace mp = geograd::models::pointcloud;

namespace {

// One EdgeConv layer (5 -> 12, k = 8) under the reference's names conv1.0 / bn1.
struct OneEdgeConv : dgcnn::DgcnnNetwork {
  OneEdgeConv() { layer = conv_bn(1, 10, 12); }
  Tensor forward(const mp::PointBatch& b) override {
    return dgcnn::edge_conv(b.xyz, geograd::points::knn(b.xyz, 8), layer);
  }
  dgcnn::ConvBn layer;
};

// The generator's config: dropout off (it is random).
mp::PointModelConfig small_config(const std::string& task, int classes, int k, int emb_dims) {
  mp::PointModelConfig c;
  c.architecture = "dgcnn";
  c.task = mp::parse_task_code(task);
  c.num_classes = classes;
  c.k = k;
  c.emb_dims = emb_dims;
  c.dropout = 0;
  return c;
}

std::unique_ptr<dgcnn::DgcnnClassifier> small_classifier() {
  dgcnn::DgcnnClassifierWidths w;
  w.edge = {16, 32};
  w.head1 = 32;
  w.head2 = 16;
  return std::make_unique<dgcnn::DgcnnClassifier>(small_config("cls", 5, 8, 64), w);
}

std::unique_ptr<dgcnn::DgcnnSegmenter> small_segmenter() {
  dgcnn::DgcnnSegmenterWidths w;
  w.edge = 8;
  w.head1 = 16;
  w.head2 = 12;
  return std::make_unique<dgcnn::DgcnnSegmenter>(small_config("seg", 4, 6, 16), w);
}

// The file with its "state_after." buffers in geograd's form (aliases dropped).
io::TensorFile without_aliases(const io::TensorFile& file, const nn::Module& model) {
  io::TensorFile out = file;
  for (auto it = out.tensors.begin(); it != out.tensors.end();)
    it = it->first.rfind("state_after.", 0) == 0 ? out.tensors.erase(it) : std::next(it);
  for (const auto& [name, t] : dgcnn::from_torch_state(golden::with_prefix(file, "state_after."), model))
    out.tensors.emplace("state_after." + name, t);
  return out;
}

// One training step of a network from `make` on the file's weights and input.
void check_step(const std::function<std::unique_ptr<mp::PointNetwork>()>& make, const std::string& file_name,
                DType dtype) {
  const io::TensorFile file = golden::read_golden(file_name);
  golden::check_step(file, dtype, 1e-9, [&](const io::TensorFile& f, DType dt, const golden::Judge& judge) {
    const auto& t = f.tensors;
    const std::unique_ptr<mp::PointNetwork> model = make();
    model->to(dt);
    model->load_state(dgcnn::from_torch_state(golden::with_prefix(f, "state."), *model));  // strict
    model->train();
    mp::PointBatch batch;
    batch.xyz = t.at("input").to(dt).set_requires_grad();
    const Tensor out = model->forward(batch);
    Tensor loss;
    if (t.count("target")) {
      CrossEntropyOptions o;
      o.label_smoothing = mp::torch_label_smoothing(0.2, static_cast<int>(out.size(1)));
      loss = cross_entropy(out, t.at("target"), o);
    } else {
      loss = sum(out * t.at("loss_weights").to(dt));
    }
    loss.backward();
    golden::expect_close(out, t.at("output"), judge, "output");
    golden::expect_close(loss, t.at("loss"), judge, "loss");
    golden::expect_close(batch.xyz.grad(), t.at("grad.input"), judge, "grad.input");
    golden::expect_model_matches(*model, without_aliases(f, *model), judge, "grad.", "state_after.", {"input"});
  });
}

class DgcnnGolden : public ::testing::TestWithParam<DType> {};

}  // namespace

TEST_P(DgcnnGolden, EdgeConvLayer) {
  check_step([] { return std::make_unique<OneEdgeConv>(); }, "dgcnn_edgeconv.safetensors", GetParam());
}

TEST_P(DgcnnGolden, Classifier) { check_step(small_classifier, "dgcnn_classifier.safetensors", GetParam()); }

TEST_P(DgcnnGolden, Segmenter) { check_step(small_segmenter, "dgcnn_segmenter.safetensors", GetParam()); }

INSTANTIATE_TEST_SUITE_P(PyTorch, DgcnnGolden, ::testing::Values(DType::F32, DType::F64),
                         [](const auto& info) { return std::string(dtype_name(info.param)); });

TEST(DgcnnGoldenFile, AliasThatDiffersIsRefused) {
  OneEdgeConv model;
  auto state = golden::with_prefix(golden::read_golden("dgcnn_edgeconv.safetensors"), "state.");
  Tensor changed = state.at("conv1.1.weight").clone();
  changed.data<float>()[0] += 1;
  state["conv1.1.weight"] = changed;
  EXPECT_THROW(dgcnn::from_torch_state(state, model), Error);
}

// Three training steps of the reference's recipe from the same start, in float64:
// torch SGD (momentum 0.9, weight decay 1e-4 on every parameter) at a new lr and on
// a new batch each step, DGCNN's smoothed loss. The losses of every step and all
// parameters and running statistics after the last must match (the one-step
// goldens above cannot see the momentum buffers or statistics carried across steps).
TEST(DgcnnGoldenTrajectory, ThreeSgdStepsEndWhereTheReferenceEnds) {
  const io::TensorFile file = golden::read_golden("dgcnn_classifier_sgd.safetensors");
  const auto& t = file.tensors;
  auto model = small_classifier();
  model->load_state(dgcnn::from_torch_state(golden::with_prefix(file, "state."), *model));
  model->to(DType::F64);
  model->train();
  optim::SGDOptions o;
  o.momentum = 0.9, o.weight_decay = 1e-4;
  optim::SGD sgd(model->parameters(), o);
  CrossEntropyOptions ce;
  ce.label_smoothing = mp::torch_label_smoothing(0.2, 5);
  const double lrs[] = {0.1, 0.06, 0.03};
  for (int step = 0; step < 3; ++step) {
    const std::string s = std::to_string(step);
    sgd.set_lr(lrs[step]);
    sgd.zero_grad();
    mp::PointBatch batch;
    batch.xyz = t.at("input." + s).to(DType::F64);
    const Tensor loss = cross_entropy(model->forward(batch), t.at("target." + s), ce);
    loss.backward();
    sgd.step();
    golden::expect_close(loss, t.at("loss." + s), golden::Judge{1e-10}, "loss." + s);
  }
  const std::map<std::string, Tensor> after = dgcnn::from_torch_state(golden::with_prefix(file, "final."), *model);
  const std::map<std::string, Tensor> ours = model->state();
  ASSERT_EQ(ours.size(), after.size());
  for (const auto& [name, v] : ours) {
    if (v.dtype() == DType::I64)
      EXPECT_EQ(v.to_vector<int64_t>(), after.at(name).to_vector<int64_t>()) << name;
    else
      golden::expect_close(v, after.at(name), golden::Judge{1e-10}, "final." + name);
  }
}
