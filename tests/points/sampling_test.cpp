// Farthest point sampling and ball query on hand-made clouds with known answers,
// plus properties on random clouds (FPS picks are distinct and greedy-farthest;
// ball query rows are the first inside the ball in index order).
#include "geograd/points/sampling.h"

#include <gtest/gtest.h>

#include <set>

#include "geograd/core/random.h"

namespace geograd::points {
namespace {

Tensor cloud(const std::vector<float>& xyz) {
  return Tensor::from_vector(xyz, Shape{1, static_cast<int64_t>(xyz.size() / 3), 3});
}

std::vector<int32_t> row(const Tensor& t, int64_t r) {
  const int64_t w = t.size(-1);
  return std::vector<int32_t>(t.data<int32_t>() + r * w, t.data<int32_t>() + (r + 1) * w);
}

TEST(FarthestPointSample, KnownOrderOnALine) {
  // x = 0, 1, 2, 10, 4: from 0 the farthest is 10 (index 3); then min-distances
  // 0,1,4,0,16 -> index 4 (x=4, 16 from 0 and 36 from 10); then x=2 (4 from 0 and 4)
  // vs x=1 (1): index 2; then index 1.
  const Tensor p = cloud({0, 0, 0, 1, 0, 0, 2, 0, 0, 10, 0, 0, 4, 0, 0});
  EXPECT_EQ(row(farthest_point_sample(p, 5), 0), (std::vector<int32_t>{0, 3, 4, 2, 1}));
  EXPECT_EQ(row(farthest_point_sample(p, 2), 0), (std::vector<int32_t>{0, 3}));
}

TEST(FarthestPointSample, TiesTakeTheSmallestIndex) {
  // Square corners (1,0) (0,1) (-1,0) (0,-1): from index 0 the opposite corner 2
  // is farthest (4 vs 2); then 1 and 3 tie at 2 from both picks: 1 first.
  const Tensor p = cloud({1, 0, 0, 0, 1, 0, -1, 0, 0, 0, -1, 0});
  EXPECT_EQ(row(farthest_point_sample(p, 4), 0), (std::vector<int32_t>{0, 2, 1, 3}));
  // With a centre point at index 0, all four corners tie at 1: 1 wins, then the
  // remaining three tie again (each 1 from the centre): 2, then 3 and 4.
  const Tensor q = cloud({0, 0, 0, 1, 0, 0, 0, 1, 0, -1, 0, 0, 0, -1, 0});
  EXPECT_EQ(row(farthest_point_sample(q, 5), 0), (std::vector<int32_t>{0, 1, 2, 3, 4}));
}

TEST(FarthestPointSample, BatchedPicksAreDistinctAndGreedy) {
  Rng rng(3);
  Tensor p = Tensor::empty(Shape{3, 200, 3}, DType::F64);
  for (int64_t i = 0; i < p.numel(); ++i) p.data<double>()[i] = rng.uniform(-1, 1);
  const Tensor idx = farthest_point_sample(p, 50);
  ASSERT_EQ(idx.shape(), (Shape{3, 50}));
  for (int64_t b = 0; b < 3; ++b) {
    const std::vector<int32_t> r = row(idx, b);
    EXPECT_EQ(std::set<int32_t>(r.begin(), r.end()).size(), 50u);
    EXPECT_EQ(r[0], 0);
    // Greedy property: pick s is at least as far from picks 0..s-1 as any other point.
    const double* x = p.data<double>() + b * 600;
    auto d2 = [&](int i, int j) {
      double s = 0;
      for (int c = 0; c < 3; ++c) s += (x[3 * i + c] - x[3 * j + c]) * (x[3 * i + c] - x[3 * j + c]);
      return s;
    };
    for (int s = 1; s < 50; ++s) {
      auto gap = [&](int i) {
        double m = 1e300;
        for (int t = 0; t < s; ++t) m = std::min(m, d2(i, r[t]));
        return m;
      };
      const double chosen = gap(r[s]);
      for (int i = 0; i < 200; ++i) ASSERT_LE(gap(i), chosen) << "cloud " << b << " step " << s;
    }
  }
}

TEST(FarthestPointSample, Errors) {
  const Tensor p = cloud({0, 0, 0, 1, 0, 0});
  EXPECT_THROW(farthest_point_sample(p, 3), Error);
  EXPECT_THROW(farthest_point_sample(p, 0), Error);
  EXPECT_THROW(farthest_point_sample(Tensor::zeros(Shape{2, 3}), 1), ShapeError);
  try {
    farthest_point_sample(p, 3);
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("m = 3 but the cloud has 2 points"), std::string::npos) << e.what();
  }
}

TEST(BallQuery, FirstInIndexOrderPaddedWithFirst) {
  // Points on the x axis at 0, 5, 0.1, 0.3, 0.2, 9; centre at 0, r = 0.25:
  // inside (d < r): 0 (idx 0), 0.1 (2), 0.2 (4), not 0.3.
  const Tensor p = cloud({0, 0, 0, 5, 0, 0, 0.1f, 0, 0, 0.3f, 0, 0, 0.2f, 0, 0, 9, 0, 0});
  const Tensor c = cloud({0, 0, 0, 5, 0, 0});
  const Tensor idx = ball_query(p, c, 0.25, 5);
  ASSERT_EQ(idx.shape(), (Shape{1, 2, 5}));
  EXPECT_EQ(row(idx, 0), (std::vector<int32_t>{0, 2, 4, 0, 0}));
  EXPECT_EQ(row(idx, 1), (std::vector<int32_t>{1, 1, 1, 1, 1}));
  // nsample 2: the first two in index order, not the two nearest.
  const Tensor c2 = cloud({0.19f, 0, 0});
  EXPECT_EQ(row(ball_query(p, c2, 0.25, 2), 0), (std::vector<int32_t>{0, 2}));
}

TEST(BallQuery, StrictRadiusAndEmptyBallFallsBackToNearest) {
  const Tensor p = cloud({0, 0, 0, 1, 0, 0, 3, 0, 0});
  // The point at distance exactly r = 1 is outside (d^2 < r^2 is required).
  EXPECT_EQ(row(ball_query(p, cloud({0, 0, 0}), 1.0, 3), 0), (std::vector<int32_t>{0, 0, 0}));
  // No point within 0.5 of x = 2.2: the nearest (x = 3, index 2) fills the row.
  EXPECT_EQ(row(ball_query(p, cloud({2.2f, 0, 0}), 0.5, 3), 0), (std::vector<int32_t>{2, 2, 2}));
}

TEST(BallQuery, MatchesBruteForceScanOnRandomCloud) {
  Rng rng(5);
  Tensor p = Tensor::empty(Shape{2, 300, 3});
  for (int64_t i = 0; i < p.numel(); ++i) p.data<float>()[i] = static_cast<float>(rng.uniform(-1, 1));
  const Tensor centres = Tensor::empty(Shape{2, 40, 3});
  for (int64_t b = 0; b < 2; ++b)  // the first 40 points as centres
    std::copy(p.data<float>() + b * 900, p.data<float>() + b * 900 + 120, centres.data<float>() + b * 120);
  const Tensor idx = ball_query(p, centres, 0.4, 16);
  for (int64_t b = 0; b < 2; ++b)
    for (int64_t m = 0; m < 40; ++m) {
      std::vector<int32_t> want;
      const float* c = centres.data<float>() + (b * 40 + m) * 3;
      for (int32_t i = 0; i < 300 && want.size() < 16; ++i) {
        const float* q = p.data<float>() + (b * 300 + i) * 3;
        float d = 0;
        for (int k = 0; k < 3; ++k) d += (q[k] - c[k]) * (q[k] - c[k]);
        if (d < 0.16f) want.push_back(i);
      }
      ASSERT_FALSE(want.empty());  // the centre itself is a point
      want.resize(16, want[0]);
      ASSERT_EQ(row(idx, b * 40 + m), want) << "cloud " << b << " centre " << m;
    }
}

TEST(BallQuery, Errors) {
  const Tensor p = cloud({0, 0, 0, 1, 0, 0});
  EXPECT_THROW(ball_query(p, cloud({0, 0, 0}), 0.0, 4), Error);
  EXPECT_THROW(ball_query(p, cloud({0, 0, 0}), 0.5, 0), Error);
  EXPECT_THROW(ball_query(p, Tensor::zeros(Shape{2, 1, 3}), 0.5, 2), ShapeError);
  Tensor bad = p.clone();
  bad.data<float>()[4] = std::nanf("");
  EXPECT_THROW(ball_query(bad, cloud({0, 0, 0}), 0.5, 2), Error);
}

}  // namespace
}  // namespace geograd::points
