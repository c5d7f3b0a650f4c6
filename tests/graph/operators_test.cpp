// gcn_norm, scaled_laplacian and with_self_loops against their dense formulas.
#include <gtest/gtest.h>

#include <cmath>

#include "geograd/graph/operators.h"
#include "graph/graph_test_util.h"

using namespace geograd;
using namespace geograd::graph;
using geograd::graph::testing::dense;

namespace {
// 0 - 1 - 2 path with weights 2 and 0.5 (both directions), a self loop of weight 3
// on node 1, node 3 isolated.
CsrGraph weighted_path() {
  return from_edges(4, {0, 1, 1, 1, 2}, {1, 0, 1, 2, 1}, Tensor::from_vector<double>({2, 2, 3, 0.5, 0.5}, Shape{5}));
}
}  // namespace

TEST(GraphOperators, GcnNormIsSymmetricNormalisationWithRemainingSelfLoops) {
  const CsrGraph g = weighted_path();
  const CsrGraph a = gcn_norm(g);
  EXPECT_EQ(a.values().dtype(), DType::F64);  // the graph's values keep their dtype
  // A + I with node 1's own loop (3) kept: rows 0..3 sum to 3, 5.5, 1.5, 1.
  std::vector<double> want = dense(g);
  for (int i : {0, 2, 3}) want[i * 4 + i] = 1;
  const double deg[4] = {3, 5.5, 1.5, 1};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) want[i * 4 + j] /= std::sqrt(deg[i] * deg[j]);
  const std::vector<double> got = dense(a);
  for (int k = 0; k < 16; ++k) EXPECT_NEAR(got[k], want[k], 1e-15) << "entry " << k;
  EXPECT_EQ(a.num_edges(), 8);  // 4 edges + 4 loops, node 1's not doubled
}

TEST(GraphOperators, GcnNormOfAnUnweightedGraphUsesTheRequestedDtype) {
  const CsrGraph a = gcn_norm(from_edges(2, {0, 1}, {1, 0}), DType::F32);
  EXPECT_EQ(a.values().dtype(), DType::F32);
  for (float v : a.values().to_vector<float>()) EXPECT_FLOAT_EQ(v, 0.5f);  // deg 2 everywhere
}

TEST(GraphOperators, ScaledLaplacianWithLambdaTwoIsMinusNormalisedAdjacency) {
  const CsrGraph g = weighted_path();
  const CsrGraph l = scaled_laplacian(g);
  // Self loops ignored: degrees 2, 2.5, 0.5, 0 (isolated: D^-1/2 = 0).
  const double dinv[4] = {1 / std::sqrt(2.0), 1 / std::sqrt(2.5), 1 / std::sqrt(0.5), 0};
  const std::vector<double> a = dense(g), got = dense(l);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      EXPECT_NEAR(got[i * 4 + j], i == j ? 0.0 : -dinv[i] * a[i * 4 + j] * dinv[j], 1e-15) << i << ", " << j;
  for (const auto& [r, c] : l.edge_list()) EXPECT_NE(r, c) << "no diagonal entries at lambda_max 2";
}

TEST(GraphOperators, ScaledLaplacianWithAnotherLambdaHasItsDiagonal) {
  const CsrGraph g = weighted_path();
  const std::vector<double> two = dense(scaled_laplacian(g)), other = dense(scaled_laplacian(g, 1.5));
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      EXPECT_NEAR(other[i * 4 + j], i == j ? 2 / 1.5 - 1 : two[i * 4 + j] * 2 / 1.5, 1e-15) << i << ", " << j;
  EXPECT_THROW(scaled_laplacian(g, 0.0), Error);
}

TEST(GraphOperators, WithSelfLoopsPutsExactlyOneLoopOnEveryNode) {
  const CsrGraph l = with_self_loops(weighted_path());
  EXPECT_FALSE(l.values().defined());
  EXPECT_EQ(l.edge_list(), (std::vector<std::pair<int32_t, int32_t>>{
                               {0, 0}, {0, 1}, {1, 0}, {1, 1}, {1, 2}, {2, 1}, {2, 2}, {3, 3}}));
}

TEST(GraphOperators, RefuseMultiHeadWeights) {
  const CsrGraph g = from_edges(2, {0, 1}, {1, 0}, Tensor::ones(Shape{2, 2}));
  EXPECT_THROW(gcn_norm(g), ShapeError);
}
