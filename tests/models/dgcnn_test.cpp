// DGCNN networks: the reference's parameter count and names, torch-default init,
// shapes and gradients of both networks, per-sample independence of the graph
// (eval), invariance to the order of the points, and loading a torch-style
// state_dict (4-D conv weights, "convN.1.*" aliases). The numbers themselves are
// checked against PyTorch in tests/golden/dgcnn_golden_test.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "geograd/core/random.h"
#include "geograd/models/pointcloud/config_json.h"
#include "geograd/models/dgcnn/networks.h"
#include "geograd/ops/elementwise.h"
#include "geograd/ops/index.h"
#include "geograd/ops/loss.h"
#include "geograd/optim/sgd.h"
#include "geograd/ops/linalg.h"
#include "geograd/ops/normalize.h"
#include "geograd/points/edge_conv.h"
#include "geograd/points/knn.h"
#include "geograd/ops/reduce.h"
#include "geograd/ops/shape.h"
#include "models/points_test_data.h"

using namespace geograd;
using namespace geograd::models;
namespace mp = geograd::models::pointcloud;
using dgcnn::DgcnnClassifier;
using dgcnn::DgcnnSegmenter;

using geograd::testing::max_abs_diff;

namespace {

mp::PointModelConfig config(const std::string& task, int classes, int k = 20) {
  mp::PointModelConfig c;
  c.architecture = "dgcnn";
  c.task = mp::parse_task_code(task);
  c.num_classes = classes;
  c.k = k;
  return c;
}

mp::PointBatch cloud(int64_t B, int64_t N, DType dt = DType::F32) {
  mp::PointBatch b;
  b.xyz = Tensor::uniform({B, N, 3}, -1, 1, dt);
  return b;
}

// Row b of a (B, ...) tensor as a (1, ...) tensor.
Tensor sample(const Tensor& t, int64_t b) { return slice(t, 0, b, b + 1); }

// Every parameter gets a finite, nonzero gradient, except those named in
// `exactly_zero`: a bias right before a training-mode BatchNorm cancels in the
// normalisation, so its gradient is zero in exact arithmetic (the fused layer
// returns exactly that).
void expect_all_grads(const nn::Module& m, const std::set<std::string>& exactly_zero = {}) {
  for (const auto& [name, p] : m.named_parameters()) {
    ASSERT_TRUE(p.grad().defined()) << name << " got no gradient";
    double norm = 0;
    for (double v : p.grad().to(DType::F64).to_vector<double>()) norm += v * v;
    if (exactly_zero.count(name)) EXPECT_EQ(norm, 0.0) << name;
    else EXPECT_TRUE(std::isfinite(norm) && norm > 0) << name << ": gradient norm^2 " << norm;
  }
}

}  // namespace

TEST(Dgcnn, ParameterCountAndNamesMatchTheReference) {
  DgcnnClassifier net(config("cls", 40));
  EXPECT_EQ(net.num_parameters(), 1809576);
  std::set<std::string> names;
  for (const auto& [name, p] : net.named_parameters()) names.insert(name);
  for (const char* n : {"conv1.0.weight", "conv4.0.weight", "conv5.0.weight", "bn1.weight", "bn5.bias", "linear1.weight",
                        "bn6.weight", "linear2.bias", "bn7.bias", "linear3.weight", "linear3.bias"})
    EXPECT_TRUE(names.count(n)) << n;
  EXPECT_FALSE(names.count("linear1.bias"));
  EXPECT_EQ(net.state().at("conv4.0.weight").shape(), Shape({256, 256}));
  EXPECT_EQ(net.state().at("bn3.running_var").shape(), Shape({128}));
}

TEST(Dgcnn, TorchDefaultInit) {
  manual_seed(3);
  DgcnnClassifier net(config("cls", 10));
  const auto s = net.state();
  for (const auto& [name, bound] : std::vector<std::pair<std::string, double>>{
           {"conv1.0.weight", 1 / std::sqrt(6.0)}, {"conv5.0.weight", 1 / std::sqrt(512.0)},
           {"linear2.bias", 1 / std::sqrt(512.0)}}) {
    const auto v = s.at(name).to_vector<float>();
    double lo = 1, hi = -1;
    for (float x : v) lo = std::min<double>(lo, x), hi = std::max<double>(hi, x);
    EXPECT_LE(hi, bound) << name;
    EXPECT_GE(lo, -bound) << name;
    EXPECT_GT(hi - lo, bound) << name << " looks constant";
  }
  EXPECT_EQ(s.at("bn2.weight").to_vector<float>(), std::vector<float>(64, 1.0f));
  EXPECT_EQ(s.at("bn6.bias").to_vector<float>(), std::vector<float>(512, 0.0f));
}

TEST(Dgcnn, ClassifierTrainsEveryParameter) {
  manual_seed(4);
  auto c = config("cls", 7, 6);
  c.emb_dims = 64;
  DgcnnClassifier net(c);
  const Tensor out = net.forward(cloud(3, 40));
  ASSERT_EQ(out.shape(), Shape({3, 7}));
  sum(out * Tensor::uniform(out.shape(), -1, 1)).backward();
  expect_all_grads(net, {"linear2.bias"});  // linear2 feeds bn7
}

TEST(Dgcnn, EvalGraphStaysInsideEachSampleAndIgnoresPointOrder) {
  manual_seed(5);
  auto c = config("cls", 4, 8);
  c.emb_dims = 32;
  DgcnnClassifier net(c);
  net.to(DType::F64);
  net.forward(cloud(4, 30, DType::F64));  // non-trivial running statistics
  net.eval();
  const mp::PointBatch batch = cloud(2, 30, DType::F64);
  const Tensor both = net.forward(batch);
  mp::PointBatch one;
  one.xyz = sample(batch.xyz, 1);
  EXPECT_LT(max_abs_diff(net.forward(one), sample(both, 1)), 1e-12);
  std::vector<int32_t> perm(30);
  for (int i = 0; i < 30; ++i) perm[i] = (i * 7 + 3) % 30;
  one.xyz = index_select(one.xyz, 1, Tensor::from_vector(perm, {30}));
  EXPECT_LT(max_abs_diff(net.forward(one), sample(both, 1)), 1e-12);
}

TEST(Dgcnn, SegmenterWithCategoriesAndNormals) {
  manual_seed(6);
  auto c = config("seg", 6, 5);
  c.emb_dims = 64;
  c.num_categories = 4;
  c.input_features = 3;
  DgcnnSegmenter net(c);
  std::set<std::string> names;
  for (const auto& [name, p] : net.named_parameters()) names.insert(name);
  for (const char* n : {"conv1.0.weight", "conv2.0.weight", "conv5.0.weight", "conv8.0.weight", "bn8.weight",
                        "conv9.weight", "conv_category.0.weight", "bn_category.weight"})
    EXPECT_TRUE(names.count(n)) << n;
  EXPECT_FALSE(names.count("conv9.bias"));
  EXPECT_EQ(net.state().at("conv1.0.weight").shape(), Shape({64, 12}));
  EXPECT_EQ(net.state().at("conv7.0.weight").shape(), Shape({512, 64 + 64 + 192}));

  mp::PointBatch b = cloud(2, 24);
  b.features = Tensor::uniform({2, 24, 3}, -1, 1);
  std::vector<float> onehot = {0, 1, 0, 0, 0, 0, 0, 1};
  b.category = Tensor::from_vector(onehot, {2, 4});
  const Tensor out = net.forward(b);
  ASSERT_EQ(out.shape(), Shape({2, 24, 6}));
  sum(out * Tensor::uniform(out.shape(), -1, 1)).backward();
  expect_all_grads(net);

  b.category = Tensor();
  try {
    net.forward(b);
    ADD_FAILURE() << "a missing category must be refused";
  } catch (const ShapeError& e) {
    EXPECT_NE(std::string(e.what()).find("DgcnnSegmenter: the config takes a one-hot category"), std::string::npos)
        << e.what();
  }
}

TEST(Dgcnn, SegmenterReferenceShapeWithoutCategories) {
  auto c = config("seg", 13);
  DgcnnSegmenter net(c);
  EXPECT_EQ(net.state().at("conv6.0.weight").shape(), Shape({1024, 192}));
  EXPECT_EQ(net.state().at("conv7.0.weight").shape(), Shape({512, 1216}));  // semseg: 1024 + 192
  EXPECT_EQ(net.state().count("conv_category.0.weight"), 0u);
}

TEST(Dgcnn, LoadsATorchStyleStateDict) {
  manual_seed(7);
  DgcnnClassifier a(config("cls", 40)), b(config("cls", 40));
  std::map<std::string, Tensor> torch_state;
  for (const auto& [name, t] : a.state()) {
    const bool conv = name.rfind("conv", 0) == 0;
    torch_state[name] = conv ? t.view_as_shape(Shape({t.size(0), t.size(1), 1, 1})) : t;
    if (name.rfind("bn", 0) == 0 && name.find('.') <= 3 && name[2] <= '5')  // bn1..bn5 sit inside conv1..conv5
      torch_state["conv" + name.substr(2, 1) + ".1" + name.substr(3)] = t;
  }
  b.load_state(dgcnn::from_torch_state(torch_state, b));  // strict
  for (const auto& [name, t] : a.state())
    EXPECT_EQ(max_abs_diff(t, b.state().at(name)), 0.0) << name;
}

// The segmenter's two-layer block (first layer as P[idx] + Q) against the
// reference form on the (B, N, k, 2C) edge features, float64, train mode.
TEST(Dgcnn, TwoLayerEdgeBlockMatchesTheReferenceForm) {
  manual_seed(8);
  auto make = [](int64_t in, int64_t out) {
    dgcnn::ConvBn l;
    l.conv = std::make_shared<nn::Linear>(in, out, false);
    l.bn = std::make_shared<nn::BatchNorm>(out);
    l.conv->to(DType::F64);
    l.bn->to(DType::F64);
    return l;
  };
  const dgcnn::ConvBn a1 = make(8, 6), a2 = make(6, 5), b1 = make(8, 6), b2 = make(6, 5);
  b1.conv->load_state(a1.conv->state());
  b2.conv->load_state(a2.conv->state());
  Tensor x = Tensor::uniform({2, 15, 4}, -1, 1, DType::F64).set_requires_grad();
  Tensor xr = x.detach().clone().set_requires_grad();
  const Tensor idx = geograd::points::knn(x.detach(), 5);
  const Tensor got = dgcnn::edge_conv2(x, idx, a1, a2);
  Tensor e = linear(geograd::points::neighbour_offsets_and_centres(xr, idx), b1.conv->weight);  // (B, N, k, 6)
  e = leaky_relu(reshape((*b1.bn)(reshape(e, {-1, 6})), {2, 15, 5, 6}), 0.2);
  e = leaky_relu(reshape((*b2.bn)(reshape(linear(e, b2.conv->weight), {-1, 5})), {2, 15, 5, 5}), 0.2);
  const Tensor want = max(e, {2});
  EXPECT_LT(max_abs_diff(got, want), 1e-12);
  const Tensor seed = Tensor::uniform(want.shape(), -1, 1, DType::F64);
  got.backward(seed);
  want.backward(seed);
  EXPECT_LT(max_abs_diff(x.grad(), xr.grad()), 1e-11);
  EXPECT_LT(max_abs_diff(a1.conv->weight.grad(), b1.conv->weight.grad()), 1e-11);
  EXPECT_LT(max_abs_diff(a2.bn->weight.grad(), b2.bn->weight.grad()), 1e-11);
  EXPECT_LT(max_abs_diff(a1.bn->running_var, b1.bn->running_var), 1e-12);
}

// End to end: a small DGCNN learns to tell spheres from flat discs in a few SGD
// steps, and classifies fresh clouds in eval mode (running statistics).
TEST(Dgcnn, LearnsSpheresFromDiscs) {
  manual_seed(9);
  auto make_batch = [](int64_t B, int64_t N) {
    Tensor xyz = Tensor::normal({B, N, 3}, 0, 1);
    float* p = xyz.data<float>();
    std::vector<int32_t> labels(B);
    for (int64_t b = 0; b < B; ++b) {
      labels[b] = static_cast<int32_t>(b % 2);
      for (int64_t i = 0; i < N; ++i) {
        float* q = p + (b * N + i) * 3;
        if (labels[b] == 1) q[2] *= 0.05f;  // disc: flattened Gaussian
        const float r = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
        if (labels[b] == 0)
          for (int d = 0; d < 3; ++d) q[d] /= r;  // sphere surface
      }
    }
    return std::make_pair(xyz, Tensor::from_vector(labels, {B}));
  };
  auto c = config("cls", 2, 8);
  c.emb_dims = 32;
  c.dropout = 0;
  dgcnn::DgcnnClassifierWidths w;
  w.edge = {16, 16};
  w.head1 = 32;
  w.head2 = 16;
  DgcnnClassifier net(c, w);
  optim::SGDOptions so;
  so.lr = 0.05, so.momentum = 0.9;
  optim::SGD sgd(net.parameters(), so);
  double first = 0, last = 0;
  for (int step = 0; step < 20; ++step) {
    auto [xyz, y] = make_batch(8, 48);
    mp::PointBatch b;
    b.xyz = xyz;
    sgd.zero_grad();
    const Tensor loss = cross_entropy(net.forward(b), y);
    loss.backward();
    sgd.step();
    (step == 0 ? first : last) = loss.item();
  }
  EXPECT_LT(last, 0.3 * first) << "first loss " << first << ", last " << last;
  net.eval();
  auto [xyz, y] = make_batch(16, 64);
  mp::PointBatch b;
  b.xyz = xyz;
  const std::vector<float> logits = net.forward(b).to_vector<float>();
  int correct = 0;
  for (int i = 0; i < 16; ++i) correct += (logits[2 * i + 1] > logits[2 * i]) == (y.to_vector<int32_t>()[i] == 1);
  EXPECT_GE(correct, 15);
}
