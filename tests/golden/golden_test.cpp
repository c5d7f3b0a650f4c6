// Golden tests against PyTorch: tests/golden/make_goldens.py ran each model once in
// torch (float64, from float32 weights and inputs) and saved the inputs, the
// state_dict, the outputs, the loss, every gradient and the buffers after the
// step. Here geograd rebuilds the same models from its nn modules, loads that
// state under torch's names, runs one training step and must reproduce all of it:
// in float64 within 1e-10 relative to the largest magnitude of the tensor
// compared, in float32 within the bounds golden_util.h derives from float64.
#include <gtest/gtest.h>

#include <functional>
#include <memory>

#include "geograd/nn/linear.h"
#include "geograd/nn/mlp.h"
#include "geograd/nn/norm.h"
#include "geograd/ops/elementwise.h"
#include "geograd/ops/loss.h"
#include "golden/golden_util.h"

using namespace geograd;

namespace {

// torch: Linear(5,8,bias=False) BatchNorm1d(8) ReLU Linear(8,12) GroupNorm(3,12) GELU
// Linear(12,12) LayerNorm(12) Linear(12,4), channels-last (B, N, C).
struct ConvNorm : nn::Layer {
  ConvNorm() {
    conv1 = register_module("conv1", std::make_shared<nn::Linear>(5, 8, /*bias=*/false));
    bn = register_module("bn", std::make_shared<nn::BatchNorm>(8));
    conv2 = register_module("conv2", std::make_shared<nn::Linear>(8, 12));
    gn = register_module("gn", std::make_shared<nn::GroupNorm>(3, 12));
    conv3 = register_module("conv3", std::make_shared<nn::Linear>(12, 12));
    ln = register_module("ln", std::make_shared<nn::LayerNorm>(12));
    head = register_module("head", std::make_shared<nn::Linear>(12, 4));
  }
  Tensor forward(const Tensor& x) override {
    Tensor h = relu((*bn)((*conv1)(x)));
    h = gelu((*gn)((*conv2)(h)));
    h = (*ln)((*conv3)(h));
    return (*head)(h);
  }
  std::shared_ptr<nn::Linear> conv1, conv2, conv3, head;
  std::shared_ptr<nn::BatchNorm> bn;
  std::shared_ptr<nn::GroupNorm> gn;
  std::shared_ptr<nn::LayerNorm> ln;
};

struct GoldenCase {
  std::string name;  // tests/golden/data/<name>.safetensors
  std::function<std::shared_ptr<nn::Layer>()> build;
  bool class_weights;
  double label_smoothing;
};

void PrintTo(const GoldenCase& c, std::ostream* os) { *os << c.name; }

std::vector<GoldenCase> cases() {
  return {
      {"mlp", [] { return std::make_shared<nn::MLP>(std::vector<int64_t>{6, 16, 12, 5}); }, false, 0.0},
      {"conv_norm", [] { return std::make_shared<ConvNorm>(); }, true, 0.1},
  };
}

class Golden : public ::testing::TestWithParam<std::tuple<GoldenCase, DType>> {};

}  // namespace

TEST_P(Golden, MatchesPyTorch) {
  const auto& [c, dtype] = GetParam();
  golden::check_step(golden::read_golden(c.name + ".safetensors"), dtype, 1e-10,
                     [&c = c](const io::TensorFile& file, DType dt, const golden::Judge& judge) {
                       const auto& t = file.tensors;
                       std::shared_ptr<nn::Layer> model = c.build();
                       model->to(dt);
                       model->load_state(golden::with_prefix(file, "state."));  // strict: names match torch's
                       model->train();

                       Tensor x = t.at("input").to(dt).set_requires_grad();
                       CrossEntropyOptions loss_options;
                       loss_options.label_smoothing = c.label_smoothing;
                       if (c.class_weights) loss_options.weights = t.at("class_weights").to(dt);
                       const Tensor out = (*model)(x);
                       const Tensor loss = cross_entropy(out, t.at("target"), loss_options);
                       loss.backward();

                       golden::expect_close(out, t.at("output"), judge, "output");
                       golden::expect_close(loss, t.at("loss"), judge, "loss");
                       golden::expect_close(x.grad(), t.at("grad.input"), judge, "grad.input");
                       golden::expect_model_matches(*model, file, judge, "grad.", "state_after.", {"input"});
                     });
}

INSTANTIATE_TEST_SUITE_P(PyTorch, Golden,
                         ::testing::Combine(::testing::ValuesIn(cases()), ::testing::Values(DType::F32, DType::F64)),
                         [](const auto& info) {
                           return std::get<0>(info.param).name + "_" + dtype_name(std::get<1>(info.param));
                         });
