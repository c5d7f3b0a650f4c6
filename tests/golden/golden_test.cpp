// Golden tests against PyTorch: tests/golden/make_goldens.py ran each model once in
// torch (float64, from float32 weights and inputs) and saved the inputs, the
// state_dict, the outputs, the loss, every gradient and the buffers after the
// step. Here geograd rebuilds the same models from its nn modules, loads that
// state under torch's names, runs one training step and must reproduce all of it:
// in float32 within 1e-5 and in float64 within 1e-10, each relative to the
// largest magnitude of the tensor compared (a max-norm relative error, so an
// entry near zero is not held to a relative bound it cannot meet in float32).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>
#include <set>

#include "geograd/io/safetensors.h"
#include "geograd/nn/linear.h"
#include "geograd/nn/mlp.h"
#include "geograd/nn/norm.h"
#include "geograd/ops/elementwise.h"
#include "geograd/ops/loss.h"

using namespace geograd;

namespace {

const std::string kGoldenDir = std::string(GEOGRAD_TEST_DATA) + "/../golden/data/";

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

std::map<std::string, Tensor> with_prefix(const io::TensorFile& f, const std::string& prefix) {
  std::map<std::string, Tensor> out;
  for (const auto& [name, t] : f.tensors)
    if (name.rfind(prefix, 0) == 0) out.emplace(name.substr(prefix.size()), t);
  return out;
}

// max |got - want| <= rtol * max |want|, both compared in float64.
void expect_close(const Tensor& got, const Tensor& want, double rtol, const std::string& what) {
  ASSERT_TRUE(got.defined()) << what << " was not computed";
  ASSERT_EQ(got.shape(), want.shape()) << what;
  const std::vector<double> g = got.to(DType::F64).to_vector<double>(), w = want.to(DType::F64).to_vector<double>();
  double scale = 0, err = 0;
  size_t worst = 0;
  for (size_t i = 0; i < w.size(); ++i) {
    scale = std::max(scale, std::abs(w[i]));
    if (std::abs(g[i] - w[i]) > err) err = std::abs(g[i] - w[i]), worst = i;
  }
  EXPECT_LE(err, rtol * scale) << what << ": max error " << err << " at element " << worst << " (got " << g[worst]
                               << ", want " << w[worst] << "), scale " << scale;
}

class Golden : public ::testing::TestWithParam<std::tuple<GoldenCase, DType>> {};

}  // namespace

TEST_P(Golden, MatchesPyTorch) {
  const auto& [c, dtype] = GetParam();
  const double rtol = dtype == DType::F32 ? 1e-5 : 1e-10;
  const io::TensorFile file = io::read_safetensors(kGoldenDir + c.name + ".safetensors");
  const auto& t = file.tensors;

  std::shared_ptr<nn::Layer> model = c.build();
  model->load_state(with_prefix(file, "state."));  // strict: the architectures match name for name
  model->to(dtype);
  model->train();

  Tensor x = t.at("input").to(dtype).set_requires_grad();
  CrossEntropyOptions loss_options;
  loss_options.label_smoothing = c.label_smoothing;
  if (c.class_weights) loss_options.weights = t.at("class_weights").to(dtype);
  const Tensor out = (*model)(x);
  const Tensor loss = cross_entropy(out, t.at("target"), loss_options);
  loss.backward();

  expect_close(out, t.at("output"), rtol, "output");
  expect_close(loss, t.at("loss"), rtol, "loss");
  expect_close(x.grad(), t.at("grad.input"), rtol, "grad.input");

  // Every gradient and buffer in the file is checked, and every parameter has one.
  const auto grads = with_prefix(file, "grad.");
  std::set<std::string> checked = {"input"};
  for (const auto& [name, p] : model->named_parameters()) {
    ASSERT_TRUE(grads.count(name)) << "no golden gradient for parameter " << name;
    expect_close(p.grad(), grads.at(name), rtol, "grad." + name);
    checked.insert(name);
  }
  EXPECT_EQ(checked.size(), grads.size()) << "the file has gradients for parameters geograd's model lacks";
  const auto after = with_prefix(file, "state_after.");
  EXPECT_EQ(after.size(), model->named_buffers().size());
  for (const auto& [name, b] : model->named_buffers()) {
    ASSERT_TRUE(after.count(name)) << "no golden value for buffer " << name;
    if (b.dtype() == DType::I64)
      EXPECT_EQ(b.to_vector<int64_t>(), after.at(name).to_vector<int64_t>()) << name;
    else
      expect_close(b, after.at(name), rtol, "state_after." + name);
  }
}

INSTANTIATE_TEST_SUITE_P(PyTorch, Golden,
                         ::testing::Combine(::testing::ValuesIn(cases()), ::testing::Values(DType::F32, DType::F64)),
                         [](const auto& info) {
                           return std::get<0>(info.param).name + "_" + dtype_name(std::get<1>(info.param));
                         });
