// GCNConv, ChebConv and GATConv: PyG's parameter names and shapes, their initial
// values, the formulas on small graphs, dropout and errors. The values against
// PyG itself are in tests/golden/graph_golden_test.cpp.
#include <gtest/gtest.h>

#include <cmath>

#include "geograd/core/random.h"
#include "geograd/graph/cheb_conv.h"
#include "geograd/graph/gat_conv.h"
#include "geograd/graph/gcn_conv.h"
#include "geograd/graph/operators.h"
#include "geograd/nn/init.h"
#include "graph/graph_test_util.h"

using namespace geograd;
using namespace geograd::graph;
using geograd::graph::testing::dense;

namespace {
std::map<std::string, Shape> shapes(const nn::Module& m) {
  std::map<std::string, Shape> out;
  for (const auto& [name, t] : m.named_parameters()) out.emplace(name, t.shape());
  return out;
}

double max_abs(const Tensor& t) {
  double m = 0;
  for (double v : t.to(DType::F64).to_vector<double>()) m = std::max(m, std::abs(v));
  return m;
}

// A ring of n nodes, both directions.
CsrGraph ring(int32_t n) {
  std::vector<int32_t> t, s;
  for (int32_t i = 0; i < n; ++i) t.push_back(i), s.push_back((i + 1) % n), t.push_back((i + 1) % n), s.push_back(i);
  return from_edges(n, t, s);
}

// y = m x for a dense N x N m and x (N, F), float64.
std::vector<double> dense_times(const std::vector<double>& m, const std::vector<double>& x, int64_t N, int64_t F) {
  std::vector<double> y(N * F, 0.0);
  for (int64_t i = 0; i < N; ++i)
    for (int64_t j = 0; j < N; ++j)
      for (int64_t f = 0; f < F; ++f) y[i * F + f] += m[i * N + j] * x[j * F + f];
  return y;
}

// x (N, in) W^T for W (out, in), float64.
std::vector<double> times_weight(const Tensor& x, const Tensor& w) {
  const int64_t N = x.size(0), in = x.size(1), out = w.size(0);
  const std::vector<double> px = x.to_vector<double>(), pw = w.to_vector<double>();
  std::vector<double> y(N * out, 0.0);
  for (int64_t i = 0; i < N; ++i)
    for (int64_t o = 0; o < out; ++o)
      for (int64_t c = 0; c < in; ++c) y[i * out + o] += px[i * in + c] * pw[o * in + c];
  return y;
}
}  // namespace

TEST(GraphConv, ParametersHavePyGsNamesAndShapes) {
  EXPECT_EQ(shapes(GCNConv(5, 7)), (std::map<std::string, Shape>{{"bias", Shape{7}}, {"lin.weight", Shape{7, 5}}}));
  EXPECT_EQ(shapes(ChebConv(5, 7, 2)), (std::map<std::string, Shape>{
                                           {"bias", Shape{7}}, {"lins.0.weight", Shape{7, 5}}, {"lins.1.weight", Shape{7, 5}}}));
  GATOptions o;
  o.heads = 3;
  EXPECT_EQ(shapes(GATConv(5, 4, o)), (std::map<std::string, Shape>{{"att_dst", Shape{1, 3, 4}},
                                                                     {"att_src", Shape{1, 3, 4}},
                                                                     {"bias", Shape{12}},
                                                                     {"lin.weight", Shape{12, 5}}}));
  o.concat = false;
  o.bias = false;
  EXPECT_EQ(shapes(GATConv(5, 4, o)).count("bias"), 0u);
}

TEST(GraphConv, InitialisationIsGlorotWithZeroBias) {
  manual_seed(3);
  GCNConv gcn(40, 60);
  EXPECT_LE(max_abs(gcn.lin->weight), std::sqrt(6.0 / 100));
  EXPECT_GT(max_abs(gcn.lin->weight), 0.9 * std::sqrt(6.0 / 100));  // not torch.nn.Linear's 1 / sqrt(40)
  EXPECT_EQ(max_abs(gcn.bias), 0);
  GATOptions o;
  o.heads = 4;
  GATConv gat(10, 30, o);
  // PyG's glorot on (1, H, C) bounds by sqrt(6 / (H + C)), not by torch's fans (H * C, C).
  EXPECT_LE(max_abs(gat.att_src), std::sqrt(6.0 / 34));
  EXPECT_GT(max_abs(gat.att_src), 0.9 * std::sqrt(6.0 / 34));
}

TEST(GraphConv, GcnIsNormalisedAdjacencyTimesXWPlusBias) {
  const CsrGraph g = ring(6);
  for (const auto& [in, out] : {std::pair<int64_t, int64_t>{2, 5}, {5, 2}}) {  // both product orders
    manual_seed(5);
    GCNConv conv(in, out);
    conv.to(DType::F64);
    nn::init::uniform(conv.bias, -1, 1);
    const CsrGraph a_hat = gcn_norm(g, DType::F64);
    const Tensor x = Tensor::uniform(Shape{6, in}, -1, 1, DType::F64);
    const std::vector<double> xw = times_weight(x, conv.lin->weight);
    std::vector<double> want = dense_times(dense(a_hat), xw, 6, out);
    const std::vector<double> b = conv.bias.to_vector<double>(), got = conv.forward(x, a_hat).to_vector<double>();
    for (int64_t k = 0; k < 6 * out; ++k) EXPECT_NEAR(got[k], want[k] + b[k % out], 1e-13) << in << " -> " << out;
  }
}

TEST(GraphConv, ChebWithKOneIsALinearLayerAndKThreeFollowsTheRecurrence) {
  const CsrGraph g = ring(5);
  const CsrGraph l = scaled_laplacian(g, 2.0, DType::F64);
  manual_seed(6);
  ChebConv conv(3, 2, 3);
  conv.to(DType::F64);
  nn::init::uniform(conv.bias, -1, 1);
  const Tensor x = Tensor::uniform(Shape{5, 3}, -1, 1, DType::F64);
  const std::vector<double> m = dense(l), t0 = x.to_vector<double>(), t1 = dense_times(m, t0, 5, 3);
  std::vector<double> t2 = dense_times(m, t1, 5, 3);
  for (size_t k = 0; k < t2.size(); ++k) t2[k] = 2 * t2[k] - t0[k];
  std::vector<double> want(10, 0.0);
  const std::vector<double> terms[3] = {t0, t1, t2};
  for (int k = 0; k < 3; ++k) {
    const std::vector<double> y =
        times_weight(Tensor::from_vector(terms[k], Shape{5, 3}), conv.lins->at<nn::Linear>(k)->weight);
    for (int e = 0; e < 10; ++e) want[e] += y[e];
  }
  const std::vector<double> b = conv.bias.to_vector<double>(), got = conv.forward(x, l).to_vector<double>();
  for (int e = 0; e < 10; ++e) EXPECT_NEAR(got[e], want[e] + b[e % 2], 1e-13);

  ChebConv one(3, 2, 1);
  one.to(DType::F64);
  const std::vector<double> lin = times_weight(x, one.lins->at<nn::Linear>(0)->weight),
                            got1 = one.forward(x, l).to_vector<double>();
  for (int e = 0; e < 10; ++e) EXPECT_NEAR(got1[e], lin[e], 1e-13);  // zero bias
}

TEST(GraphConv, GatNodeWithOnlyItsSelfLoopKeepsItsOwnFeatures) {
  // Node 2 has no incoming edge: its one attention weight (the self loop) is 1.
  const CsrGraph g = with_self_loops(from_edges(3, {0, 1}, {1, 0}));
  manual_seed(7);
  GATOptions o;
  o.heads = 2;
  GATConv conv(3, 2, o);
  conv.to(DType::F64);
  const Tensor x = Tensor::uniform(Shape{3, 3}, -1, 1, DType::F64);
  const std::vector<double> z = times_weight(x, conv.lin->weight), got = conv.forward(x, g).to_vector<double>();
  for (int c = 0; c < 4; ++c) EXPECT_NEAR(got[2 * 4 + c], z[2 * 4 + c], 1e-14);  // bias 0
  o.concat = false;
  GATConv mean(3, 2, o);
  mean.to(DType::F64);
  const std::vector<double> zm = times_weight(x, mean.lin->weight), gm = mean.forward(x, g).to_vector<double>();
  for (int c = 0; c < 2; ++c) EXPECT_NEAR(gm[2 * 2 + c], (zm[2 * 4 + c] + zm[2 * 4 + 2 + c]) / 2, 1e-14);
}

TEST(GraphConv, GatDropsAttentionInTrainingOnly) {
  const CsrGraph g = with_self_loops(ring(50));
  manual_seed(8);
  GATOptions o;
  o.dropout = 0.5;
  GATConv conv(4, 3, o);
  GATOptions none = o;
  none.dropout = 0;
  GATConv reference(4, 3, none);
  reference.load_state(conv.state());
  const Tensor x = Tensor::uniform(Shape{50, 4}, -1, 1);
  conv.eval();
  EXPECT_EQ(conv.forward(x, g).to_vector<float>(), reference.forward(x, g).to_vector<float>());
  conv.train();
  EXPECT_NE(conv.forward(x, g).to_vector<float>(), reference.forward(x, g).to_vector<float>());
}

TEST(GraphConv, LayersRefuseTheWrongInput) {
  const CsrGraph g = ring(4);
  GCNConv gcn(3, 2);
  EXPECT_THROW(gcn.forward(Tensor::ones(Shape{4, 2}), gcn_norm(g)), ShapeError);
  EXPECT_THROW(gcn.forward(Tensor::ones(Shape{4, 3}), g), Error);  // not normalised: no values
  EXPECT_THROW(gcn.forward(Tensor::ones(Shape{4, 3}, DType::F64), gcn_norm(g)), ShapeError);  // float32 operator
  ChebConv cheb(3, 2, 2);
  EXPECT_THROW(cheb.forward(Tensor::ones(Shape{4, 3}), g), Error);
  EXPECT_THROW(ChebConv(3, 2, 0), Error);
  GATConv gat(3, 2);
  EXPECT_THROW(gat.forward(Tensor::ones(Shape{5, 3}), with_self_loops(g)), ShapeError);
}
