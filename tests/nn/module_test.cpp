#include <gtest/gtest.h>

#include "geograd/core/random.h"
#include "geograd/nn/activation.h"
#include "geograd/nn/container.h"
#include "geograd/nn/linear.h"
#include "geograd/ops/ops.h"

using namespace geograd;
using namespace geograd::nn;

namespace {
// A U-Net-ish tree: down (ModuleList of blocks, each with a conv and a buffer), then head.
struct Block : Module {
  explicit Block(int64_t in, int64_t out) {
    conv = register_module("conv", std::make_shared<Linear>(in, out));
    scale = register_buffer("scale", Tensor::ones(Shape{out}));
  }
  std::shared_ptr<Linear> conv;
  Tensor scale;
};

struct Net : Module {
  Net(int64_t c0, int64_t c1, int64_t classes) {
    down = register_module("down", std::make_shared<ModuleList>());
    down->emplace_back<Block>(c0, c1);
    down->emplace_back<Block>(c1, c1);
    head = register_module("head", std::make_shared<Linear>(c1, classes, false));
    temperature = register_parameter("temperature", Tensor::ones(Shape{1}));
  }
  std::shared_ptr<ModuleList> down;
  std::shared_ptr<Linear> head;
  Tensor temperature;
};

std::vector<std::string> names(const NamedTensors& list) {
  std::vector<std::string> out;
  for (const auto& [n, t] : list) out.push_back(n);
  return out;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}
}  // namespace

TEST(Module, HierarchicalNamesFollowPyTorch) {
  Net net(5, 8, 3);
  EXPECT_EQ(names(net.named_parameters()),
            (std::vector<std::string>{"temperature", "down.0.conv.weight", "down.0.conv.bias", "down.1.conv.weight",
                                      "down.1.conv.bias", "head.weight"}));
  EXPECT_EQ(names(net.named_buffers()), (std::vector<std::string>{"down.0.scale", "down.1.scale"}));
  EXPECT_EQ(net.parameters().size(), 6u);
  EXPECT_EQ(net.num_parameters(), 1 + 8 * 5 + 8 + 8 * 8 + 8 + 3 * 8);
  // The handles the layers use are the registered ones.
  EXPECT_EQ(net.named_parameters()[1].second.impl(), net.down->at<Block>(0)->conv->weight.impl());
  for (const auto& t : net.parameters()) EXPECT_TRUE(t.requires_grad());
  for (const auto& [n, t] : net.named_buffers()) EXPECT_FALSE(t.requires_grad()) << n;
  EXPECT_EQ(net.state().size(), 8u);
}

TEST(Module, SequentialNamesChildrenByIndex) {
  Sequential seq;
  seq.emplace_back<Linear>(2, 4);
  seq.emplace_back<Activation>(ActivationKind::Relu);
  seq.emplace_back<Linear>(4, 1);
  EXPECT_EQ(names(seq.named_parameters()), (std::vector<std::string>{"0.weight", "0.bias", "2.weight", "2.bias"}));
  EXPECT_EQ(seq.size(), 3u);
  EXPECT_THROW(seq.at<Linear>(1), Error);  // entry 1 is an activation
  EXPECT_THROW(seq[3], Error);
  // forward chains the layers: compare with the hand-written composition.
  Tensor x = Tensor::uniform({6, 2}, -1, 1);
  const auto l0 = seq.at<Linear>(0), l2 = seq.at<Linear>(2);
  const Tensor expect = linear(relu(linear(x, l0->weight, l0->bias)), l2->weight, l2->bias);
  EXPECT_EQ(seq(x).to_vector<float>(), expect.to_vector<float>());
}

TEST(Module, RejectsBadAndDuplicateNames) {
  struct Bad : Module {
    void add(const std::string& n) { register_parameter(n, Tensor::zeros(Shape{1})); }
    void add_child(const std::string& n) { register_module(n, std::make_shared<Linear>(1, 1)); }
  } m;
  m.add("w");
  EXPECT_NE(error_of([&] { m.add("w"); }).find("'w' is already registered"), std::string::npos);
  EXPECT_NE(error_of([&] { m.add_child("w"); }).find("already registered"), std::string::npos);
  EXPECT_NE(error_of([&] { m.add("a.b"); }).find("invalid name 'a.b'"), std::string::npos);
  EXPECT_THROW(m.add(""), Error);
}

TEST(Module, TrainEvalPropagatesToEveryDescendant) {
  Net net(3, 4, 2);
  auto conv = net.down->at<Block>(1)->conv;
  EXPECT_TRUE(net.is_training() && conv->is_training());
  net.eval();
  EXPECT_FALSE(net.is_training());
  EXPECT_FALSE(net.down->is_training());
  EXPECT_FALSE(conv->is_training());
  EXPECT_FALSE(net.head->is_training());
  net.train();
  EXPECT_TRUE(conv->is_training() && net.head->is_training());
  // A child added to a module in eval mode joins it in eval mode.
  net.eval();
  auto added = net.down->emplace_back<Block>(4, 4);
  EXPECT_FALSE(added->conv->is_training());
}

TEST(Module, ApplyVisitsEveryModuleParentFirst) {
  Net net(3, 4, 2);
  std::vector<const Module*> seen;
  net.apply([&](Module& m) { seen.push_back(&m); });
  const std::vector<const Module*> expected = {&net, net.down.get(), net.down->at<Block>(0).get(),
                                               net.down->at<Block>(0)->conv.get(), net.down->at<Block>(1).get(),
                                               net.down->at<Block>(1)->conv.get(), net.head.get()};
  EXPECT_EQ(seen, expected);
  int linears = 0;
  net.apply([&](Module& m) { linears += dynamic_cast<Linear*>(&m) != nullptr; });
  EXPECT_EQ(linears, 3);
}

TEST(Module, ZeroGradClearsEveryParameter) {
  Net net(3, 4, 2);
  Tensor x = Tensor::uniform({5, 3}, -1, 1);
  Tensor h = net.down->at<Block>(0)->conv->forward(x);
  h = net.down->at<Block>(1)->conv->forward(h);
  sum(net.head->forward(h) * net.temperature).backward();
  for (const auto& [n, t] : net.named_parameters()) EXPECT_TRUE(t.grad().defined()) << n;
  net.zero_grad();
  for (const auto& [n, t] : net.named_parameters()) EXPECT_FALSE(t.grad().defined()) << n;
}

TEST(Module, LoadStateCopiesIntoTheSameTensors) {
  manual_seed(1);
  Net a(5, 8, 3);
  manual_seed(2);
  Net b(5, 8, 3);
  const auto* weight_impl = b.head->weight.impl().get();
  std::map<std::string, Tensor> state = a.state();
  state["down.0.scale"] = Tensor::full(Shape{8}, 2.5);
  const LoadResult r = b.load_state(state);
  EXPECT_TRUE(r.missing.empty() && r.unexpected.empty());
  EXPECT_EQ(b.head->weight.impl().get(), weight_impl);  // handles held elsewhere stay valid
  for (const auto& [name, t] : a.named_parameters())
    EXPECT_EQ(b.state().at(name).to_vector<float>(), t.to_vector<float>()) << name;
  EXPECT_EQ(b.down->at<Block>(0)->scale.to_vector<float>(), std::vector<float>(8, 2.5f));
  EXPECT_TRUE(b.head->weight.requires_grad());
}

TEST(Module, LoadStateConvertsFloatDtypes) {
  Linear l(2, 2);
  std::map<std::string, Tensor> state{{"weight", Tensor::from_vector<double>({1, 2, 3, 4}, {2, 2})},
                                      {"bias", Tensor::from_vector<double>({5, 6}, {2})}};
  l.load_state(state);
  EXPECT_EQ(l.weight.dtype(), DType::F32);
  EXPECT_EQ(l.weight.to_vector<float>(), (std::vector<float>{1, 2, 3, 4}));
  state["bias"] = Tensor::zeros(Shape{2}, DType::I64);
  EXPECT_NE(error_of([&] { l.load_state(state); }).find("dtype mismatch for bias: file int64, model float32"),
            std::string::npos);
}

TEST(Module, LoadStateShapeMismatchNamesTensorAndBothShapes) {
  Net small(5, 8, 3), big(5, 16, 3);
  const std::map<std::string, Tensor> before = big.state();
  std::vector<float> head_before = big.head->weight.to_vector<float>();
  const std::string msg = error_of([&] { big.load_state(small.state()); });
  EXPECT_NE(msg.find("shape mismatch for down.0.conv.weight: file (8, 5), model (16, 5)"), std::string::npos) << msg;
  EXPECT_NE(msg.find("; shape mismatch for down.0.conv.bias: file (8), model (16)"), std::string::npos) << msg;
  EXPECT_NE(msg.find("shape mismatch for down.1.conv.weight: file (8, 8), model (16, 16)"), std::string::npos) << msg;
  EXPECT_THROW(big.load_state(small.state()), ShapeError);
  EXPECT_THROW(big.load_state(small.state(), /*strict=*/false), ShapeError);
  // Nothing was written: the head (whose shape matched) keeps its values.
  EXPECT_EQ(big.head->weight.to_vector<float>(), head_before);
}

TEST(Module, LoadStateReportsMissingAndUnexpected) {
  Net net(2, 3, 2);
  std::map<std::string, Tensor> state = net.state();
  const std::vector<float> w = net.head->weight.to_vector<float>();
  state.erase("down.1.conv.bias");
  state.erase("down.0.scale");
  state["down.2.conv.weight"] = Tensor::zeros(Shape{3, 3});
  state["head.weight"] = Tensor::zeros(Shape{2, 3});
  const std::string msg = error_of([&] { net.load_state(state); });
  EXPECT_NE(msg.find("missing tensors: down.0.scale, down.1.conv.bias"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unexpected tensors: down.2.conv.weight"), std::string::npos) << msg;
  EXPECT_EQ(net.head->weight.to_vector<float>(), w);  // strict failure wrote nothing

  const LoadResult r = net.load_state(state, /*strict=*/false);
  EXPECT_EQ(r.missing, (std::vector<std::string>{"down.0.scale", "down.1.conv.bias"}));
  EXPECT_EQ(r.unexpected, (std::vector<std::string>{"down.2.conv.weight"}));
  EXPECT_EQ(net.head->weight.to_vector<float>(), std::vector<float>(6, 0.0f));  // the rest was loaded
}

TEST(Module, ToDtypeConvertsInPlaceAndKeepsHandles) {
  Sequential seq;
  auto lin = seq.emplace_back<Linear>(3, 2);
  const std::vector<float> w32 = lin->weight.to_vector<float>();
  seq.to(DType::F64);
  EXPECT_EQ(seq.named_parameters()[0].second.dtype(), DType::F64);
  EXPECT_EQ(lin->weight.dtype(), DType::F64);
  const std::vector<double> w64 = lin->weight.to_vector<double>();
  for (size_t i = 0; i < w32.size(); ++i) EXPECT_EQ(w64[i], static_cast<double>(w32[i]));
  EXPECT_EQ(seq(Tensor::ones({4, 3}, DType::F64)).dtype(), DType::F64);
  EXPECT_THROW(seq.to(DType::I32), Error);
}

TEST(Linear, ChecksInputWidth) {
  Linear l(4, 2);
  const std::string msg = error_of([&] { l(Tensor::zeros({3, 5})); });
  EXPECT_NE(msg.find("Linear(4, 2): input of shape (3, 5) does not end in 4"), std::string::npos) << msg;
  EXPECT_EQ(l(Tensor::zeros({2, 7, 4})).shape(), (Shape{2, 7, 2}));
}

TEST(Activation, ParsesNamesAndRejectsUnknown) {
  EXPECT_EQ(parse_activation("leaky_relu"), ActivationKind::LeakyRelu);
  EXPECT_EQ(parse_activation(activation_name(ActivationKind::Gelu)), ActivationKind::Gelu);
  const std::string msg = error_of([] { parse_activation("swish"); });
  EXPECT_NE(msg.find("unknown activation 'swish'"), std::string::npos) << msg;
  ActivationSpec spec;
  spec.kind = ActivationKind::LeakyRelu;
  spec.negative_slope = 0.2;
  Tensor x = Tensor::from_vector<float>({-1, 2}, {2});
  EXPECT_EQ(Activation(spec)(x).to_vector<float>(), (std::vector<float>{-0.2f, 2.0f}));
}
