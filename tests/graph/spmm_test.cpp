// spmm and segment_softmax against dense formulas, their gradients' independence
// of the thread count, and their errors.
#include <gtest/gtest.h>

#include <cmath>

#include "geograd/core/parallel.h"
#include "geograd/core/random.h"
#include "geograd/graph/segment_softmax.h"
#include "geograd/graph/spmm.h"
#include "geograd/ops/elementwise.h"
#include "geograd/ops/reduce.h"
#include "graph/graph_test_util.h"

using namespace geograd;
using namespace geograd::graph;
using geograd::graph::testing::dense;

namespace {
// A random directed graph on n nodes, about `per_row` incoming edges each.
CsrGraph random_graph(int64_t n, int per_row, uint64_t seed) {
  Rng rng(seed);
  std::vector<int32_t> t, s;
  for (int64_t i = 0; i < n; ++i)
    for (int64_t j = 0; j < n; ++j)
      if (rng.uniform(0, 1) < static_cast<double>(per_row) / n) t.push_back(i), s.push_back(j);
  return from_edges(n, t, s);
}
}  // namespace

// Widths cover every column path of the kernel: blocks of four registers, of one, and
// single columns, in float32 (8 per register) and float64 (4).
TEST(Spmm, MatchesTheDenseProductPerHead) {
  manual_seed(1);
  const CsrGraph g = random_graph(30, 5, 2);
  const int64_t N = 30, E = g.num_edges();
  for (DType dt : {DType::F32, DType::F64})
    for (const auto& [H, C] : {std::pair<int64_t, int64_t>{2, 3}, {2, 20}, {1, 45}, {3, 8}}) {
      const Tensor v = Tensor::uniform(Shape{E, H}, -1, 1, dt), x = Tensor::uniform(Shape{N, H * C}, -1, 1, dt);
      const std::vector<double> out = spmm(g, v, x).to(DType::F64).to_vector<double>(),
                                px = x.to(DType::F64).to_vector<double>();
      for (int64_t h = 0; h < H; ++h) {
        const std::vector<double> a = dense(g.with_values(v), h);
        for (int64_t i = 0; i < N; ++i)
          for (int64_t c = 0; c < C; ++c) {
            double want = 0;
            for (int64_t j = 0; j < N; ++j) want += a[i * N + j] * px[j * H * C + h * C + c];
            EXPECT_NEAR(out[i * H * C + h * C + c], want, dt == DType::F32 ? 1e-5 : 1e-13)
                << dtype_name(dt) << " H=" << H << " C=" << C;
          }
      }
    }
}

TEST(Spmm, WithoutValuesSumsIncomingEdges) {
  const CsrGraph g = from_edges(3, {0, 0, 2}, {1, 2, 0});
  const Tensor x = Tensor::from_vector<float>({1, 2, 4}, Shape{3, 1});
  EXPECT_EQ(spmm(g, x).to_vector<float>(), (std::vector<float>{6, 0, 1}));
}

TEST(Spmm, GradientsAreBitwiseTheSameForAnyThreadCount) {
  const CsrGraph g = random_graph(400, 7, 3);
  manual_seed(4);
  const Tensor v0 = Tensor::uniform(Shape{g.num_edges()}, -1, 1), x0 = Tensor::uniform(Shape{400, 64}, -1, 1);
  const Tensor w = Tensor::uniform(Shape{400, 64}, -1, 1);
  std::vector<std::vector<float>> runs;
  for (int threads : {1, 2}) {
    set_num_threads(threads);
    Tensor v = v0.clone().set_requires_grad(), x = x0.clone().set_requires_grad();
    sum(spmm(g, v, x) * w).backward();
    std::vector<float> all = v.grad().to_vector<float>(), gx = x.grad().to_vector<float>();
    all.insert(all.end(), gx.begin(), gx.end());
    runs.push_back(all);
  }
  set_num_threads(1);
  EXPECT_EQ(runs[0], runs[1]);
}

TEST(Spmm, RefusesMismatchedShapesAndDtypes) {
  const CsrGraph g = from_edges(3, {0, 1}, {1, 2});
  EXPECT_THROW(spmm(g, Tensor::ones(Shape{2}), Tensor::ones(Shape{4, 2})), ShapeError);           // N
  EXPECT_THROW(spmm(g, Tensor::ones(Shape{3}), Tensor::ones(Shape{3, 2})), ShapeError);           // E
  EXPECT_THROW(spmm(g, Tensor::ones(Shape{2}, DType::F64), Tensor::ones(Shape{3, 2})), ShapeError);  // dtype
  EXPECT_THROW(spmm(g, Tensor::ones(Shape{2, 2}), Tensor::ones(Shape{3, 3})), ShapeError);        // heads
}

TEST(SegmentSoftmax, EachRowSumsToOneAndLargeScoresStayFinite) {
  const CsrGraph g = from_edges(4, {0, 0, 0, 2, 2, 3}, {0, 1, 2, 1, 3, 3});  // node 1: no entries
  const Tensor s = Tensor::from_vector<float>({1000, 88, 999, 90, -5, -1e4f, 1, 2, 3, 4, 5, 6}, Shape{6, 2});
  const std::vector<float> y = segment_softmax(g, s).to_vector<float>();
  for (float v : y) EXPECT_TRUE(std::isfinite(v));
  EXPECT_NEAR(y[0], 1 / (1 + std::exp(-1.0) + std::exp(-1005.0)), 1e-6);  // row 0, head 0: 1000, 999, -5
  EXPECT_NEAR(y[1], 1 / (1 + std::exp(2.0)), 1e-6);                        // head 1: 88, 90, -1e4
  EXPECT_NEAR(y[0] + y[2] + y[4], 1, 1e-6);
  EXPECT_NEAR(y[1] + y[3] + y[5], 1, 1e-6);
  EXPECT_NEAR(y[6] + y[8], 1, 1e-6);
  EXPECT_FLOAT_EQ(y[10], 1);  // a row of one entry
  EXPECT_THROW(segment_softmax(g, Tensor::ones(Shape{5})), ShapeError);
}
