// recon::regular_triangulation against a brute-force oracle written from the
// definition, on generic random configurations, plus the invariants of a
// triangulated convex hull, the Delaunay case and the degenerate inputs.
#include "geograd/recon/regular_triangulation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <utility>
#include <vector>

#include "geograd/core/error.h"
#include "geograd/core/random.h"

namespace {

using geograd::Rng;
using geograd::recon::regular_triangulation;
using Triangles = std::vector<std::array<int32_t, 3>>;

struct WeightedPoints {
  std::vector<double> points;  // n x 2
  std::vector<double> weights;
  int n() const { return static_cast<int>(weights.size()); }
  double x(int i) const { return points[2 * i]; }
  double y(int i) const { return points[2 * i + 1]; }
  void add(double x, double y, double w) {
    points.push_back(x);
    points.push_back(y);
    weights.push_back(w);
  }
};

Triangles split(const std::vector<int32_t>& flat) {
  Triangles t(flat.size() / 3);
  for (size_t f = 0; f < t.size(); ++f) t[f] = {flat[3 * f], flat[3 * f + 1], flat[3 * f + 2]};
  return t;
}

// Each triangle rotated to start at its smallest index, the list sorted: the
// order regular_triangulation promises.
Triangles canonical(Triangles t) {
  for (auto& f : t) std::rotate(f.begin(), std::min_element(f.begin(), f.end()), f.end());
  std::sort(t.begin(), t.end());
  return t;
}

long double orient(const WeightedPoints& s, int a, int b, int c) {
  return (static_cast<long double>(s.x(b)) - s.x(a)) * (static_cast<long double>(s.y(c)) - s.y(a)) -
         (static_cast<long double>(s.y(b)) - s.y(a)) * (static_cast<long double>(s.x(c)) - s.x(a));
}

// The definition, O(n^4): (i, j, k) is a triangle iff every other point has positive
// power with respect to the orthocircle of the three, the circle (c, r2) with
// |c - p|^2 - w = r2 for each of them.
Triangles oracle_triangles(const WeightedPoints& s) {
  using L = long double;
  Triangles out;
  const int n = s.n();
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      for (int k = j + 1; k < n; ++k) {
        const L det = orient(s, i, j, k);
        if (det == 0) continue;
        // 2 (p_j - p_i) . c = |p_j|^2 - w_j - |p_i|^2 + w_i, the same for k.
        auto lifted = [&](int a) { return L(s.x(a)) * s.x(a) + L(s.y(a)) * s.y(a) - s.weights[a]; };
        const L ax = 2 * (L(s.x(j)) - s.x(i)), ay = 2 * (L(s.y(j)) - s.y(i)), ar = lifted(j) - lifted(i);
        const L bx = 2 * (L(s.x(k)) - s.x(i)), by = 2 * (L(s.y(k)) - s.y(i)), br = lifted(k) - lifted(i);
        const L d = ax * by - ay * bx;
        const L cx = (ar * by - ay * br) / d, cy = (ax * br - ar * bx) / d;
        auto power = [&](int a) {
          const L dx = cx - s.x(a), dy = cy - s.y(a);
          return dx * dx + dy * dy - s.weights[a];
        };
        const L r2 = power(i);
        bool empty = true;
        for (int l = 0; l < n && empty; ++l)
          if (l != i && l != j && l != k && power(l) - r2 <= 0) empty = false;
        if (empty) out.push_back(det > 0 ? std::array<int32_t, 3>{i, j, k} : std::array<int32_t, 3>{i, k, j});
      }
    }
  }
  return canonical(out);
}

// Generic configurations in about the unit square; weights uniform in
// [0, weight_scale * spacing^2], so a scale near 1 hides some points.
enum class Layout { uniform, clustered, jittered_grid };

WeightedPoints make_points(Layout layout, int n, double weight_scale, uint64_t seed) {
  Rng rng(seed);
  WeightedPoints s;
  const double spacing = 1.0 / std::sqrt(static_cast<double>(n));
  const int side = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  std::vector<std::pair<double, double>> centres;
  for (int c = 0; c < 3; ++c) centres.emplace_back(rng.uniform(), rng.uniform());
  for (int i = 0; i < n; ++i) {
    double x = 0, y = 0;
    switch (layout) {
      case Layout::uniform:
        x = rng.uniform();
        y = rng.uniform();
        break;
      case Layout::clustered: {
        const auto& [mx, my] = centres[rng.below(centres.size())];
        x = rng.normal(mx, 0.05);
        y = rng.normal(my, 0.05);
        break;
      }
      case Layout::jittered_grid:
        x = ((i % side) + rng.uniform(-0.2, 0.2)) / side;
        y = ((i / side) + rng.uniform(-0.2, 0.2)) / side;
        break;
    }
    s.add(x, y, weight_scale * spacing * spacing * rng.uniform());
  }
  return s;
}

// Andrew's monotone chain: the strict convex-hull vertices, counter-clockwise.
std::vector<int> convex_hull(const WeightedPoints& s) {
  std::vector<int> order(s.n());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return std::make_pair(s.x(a), s.y(a)) < std::make_pair(s.x(b), s.y(b)); });
  std::vector<int> hull(2 * order.size());
  int k = 0;
  for (int pass = 0; pass < 2; ++pass) {
    const int start = k;
    for (int i : order) {
      while (k >= start + 2 && orient(s, hull[k - 2], hull[k - 1], i) <= 0) --k;
      hull[k++] = i;
    }
    --k;  // each chain's last point starts the other one
    std::reverse(order.begin(), order.end());
  }
  hull.resize(k);
  return hull;
}

TEST(ReconRegularTriangulation, MatchesTheOracleOnGenericConfigurations) {
  int configurations = 0, with_hidden = 0;
  for (Layout layout : {Layout::uniform, Layout::clustered, Layout::jittered_grid}) {
    for (double weight_scale : {0.0, 0.5, 2.0}) {
      for (int n : {3, 4, 6, 10, 20, 40}) {
        for (uint64_t seed = 0; seed < 4; ++seed) {
          const WeightedPoints s = make_points(layout, n, weight_scale, 1000 * n + seed);
          const auto result = regular_triangulation(s.points, s.weights);
          const Triangles expected = oracle_triangles(s);
          const Triangles got = split(result.triangles);
          SCOPED_TRACE(testing::Message() << "layout " << static_cast<int>(layout) << " weight scale "
                                          << weight_scale << " n " << n << " seed " << seed);
          ASSERT_EQ(got, expected);
          ASSERT_FALSE(expected.empty());
          // Hidden: exactly the points the oracle puts in no triangle.
          std::vector<char> used(n, 0);
          for (const auto& t : expected)
            for (int v : t) used[v] = 1;
          std::vector<int32_t> unused;
          for (int i = 0; i < n; ++i)
            if (!used[i]) unused.push_back(i);
          ASSERT_EQ(result.hidden, unused);
          ++configurations;
          with_hidden += !unused.empty();
        }
      }
    }
  }
  EXPECT_EQ(configurations, 3 * 3 * 6 * 4);
  EXPECT_GT(with_hidden, 20);  // the weighted sets really exercise hidden points
}

// A triangulated convex hull: every triangle counter-clockwise on non-hidden points,
// each directed edge at most once (so an edge in at most two triangles, oriented
// consistently), the boundary edges as many as the hull has vertices, Euler's
// T = 2n' - h - 2, and the triangles' areas adding up to the hull's.
void expect_triangulated_hull(const WeightedPoints& s, const geograd::recon::RegularTriangulation& result) {
  const Triangles triangles = split(result.triangles);
  std::vector<char> hidden(s.n(), 0);
  for (int32_t i : result.hidden) hidden[i] = 1;
  std::vector<char> used(s.n(), 0);
  std::set<std::pair<int, int>> directed;
  long double area = 0;
  for (const auto& t : triangles) {
    const long double twice_area = orient(s, t[0], t[1], t[2]);
    ASSERT_GT(twice_area, 0) << t[0] << " " << t[1] << " " << t[2];
    area += twice_area / 2;
    for (int e = 0; e < 3; ++e) {
      ASSERT_FALSE(hidden[t[e]]) << "hidden point " << t[e] << " in a triangle";
      used[t[e]] = 1;
      ASSERT_TRUE(directed.emplace(t[e], t[(e + 1) % 3]).second) << "edge " << t[e] << "-" << t[(e + 1) % 3];
    }
  }
  int boundary_edges = 0;
  for (const auto& [a, b] : directed) boundary_edges += !directed.count({b, a});
  const std::vector<int> hull = convex_hull(s);
  long double hull_area = 0;
  for (size_t v = 0; v < hull.size(); ++v) {
    const int a = hull[v], b = hull[(v + 1) % hull.size()];
    hull_area += (static_cast<long double>(s.x(a)) * s.y(b) - static_cast<long double>(s.x(b)) * s.y(a)) / 2;
  }
  const int visible = s.n() - static_cast<int>(result.hidden.size());
  const int h = static_cast<int>(hull.size());
  for (int i = 0; i < s.n(); ++i) EXPECT_NE(used[i], hidden[i]) << "point " << i;
  EXPECT_EQ(boundary_edges, h);
  EXPECT_EQ(static_cast<int>(triangles.size()), 2 * visible - h - 2);
  EXPECT_NEAR(static_cast<double>(area), static_cast<double>(hull_area), 1e-9 * static_cast<double>(hull_area));
}

TEST(ReconRegularTriangulation, LargeSetsAreTriangulatedConvexHulls) {
  for (Layout layout : {Layout::uniform, Layout::clustered, Layout::jittered_grid}) {
    for (double weight_scale : {0.0, 1.0}) {
      const WeightedPoints s = make_points(layout, 3000, weight_scale, 7);
      SCOPED_TRACE(testing::Message() << "layout " << static_cast<int>(layout) << " weight scale " << weight_scale);
      expect_triangulated_hull(s, regular_triangulation(s.points, s.weights));
    }
  }
}

// The in-circle determinant: positive when d is inside the circle through the
// counter-clockwise a, b, c.
long double in_circle(const WeightedPoints& s, int a, int b, int c, int d) {
  long double m[3][3];
  for (int r = 0; r < 3; ++r) {
    const int p = r == 0 ? a : r == 1 ? b : c;
    const long double dx = static_cast<long double>(s.x(p)) - s.x(d), dy = static_cast<long double>(s.y(p)) - s.y(d);
    m[r][0] = dx;
    m[r][1] = dy;
    m[r][2] = dx * dx + dy * dy;
  }
  return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
         m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

TEST(ReconRegularTriangulation, EqualWeightsGiveTheDelaunayTriangulation) {
  for (Layout layout : {Layout::uniform, Layout::clustered, Layout::jittered_grid}) {
    WeightedPoints s = make_points(layout, 300, 0.0, 11);
    const auto zero = regular_triangulation(s.points, s.weights);
    EXPECT_TRUE(zero.hidden.empty());
    for (const auto& t : split(zero.triangles)) {
      for (int d = 0; d < s.n(); ++d) {
        if (d == t[0] || d == t[1] || d == t[2]) continue;
        ASSERT_LT(in_circle(s, t[0], t[1], t[2], d), 0) << "point " << d;
      }
    }
    std::fill(s.weights.begin(), s.weights.end(), 0.37);
    const auto equal = regular_triangulation(s.points, s.weights);
    EXPECT_EQ(equal.triangles, zero.triangles);
    EXPECT_TRUE(equal.hidden.empty());
  }
}

TEST(ReconRegularTriangulation, ResultDependsOnWeightDifferencesAndNotOnInputOrder) {
  const WeightedPoints s = make_points(Layout::uniform, 500, 1.0, 3);
  const auto result = regular_triangulation(s.points, s.weights);
  ASSERT_FALSE(result.hidden.empty());

  WeightedPoints shifted = s;
  for (double& w : shifted.weights) w += 5.0;
  const auto shifted_result = regular_triangulation(shifted.points, shifted.weights);
  EXPECT_EQ(shifted_result.triangles, result.triangles);
  EXPECT_EQ(shifted_result.hidden, result.hidden);

  // Point i of the permuted set is point perm[i] of s.
  Rng rng(5);
  const std::vector<int> perm = rng.permutation(s.n());
  WeightedPoints permuted;
  for (int i : perm) permuted.add(s.x(i), s.y(i), s.weights[i]);
  const auto permuted_result = regular_triangulation(permuted.points, permuted.weights);
  Triangles mapped = split(permuted_result.triangles);
  for (auto& t : mapped)
    for (int32_t& v : t) v = perm[v];
  EXPECT_EQ(canonical(mapped), split(result.triangles));
  std::vector<int32_t> hidden;
  for (int32_t v : permuted_result.hidden) hidden.push_back(perm[v]);
  std::sort(hidden.begin(), hidden.end());
  EXPECT_EQ(hidden, result.hidden);
}

TEST(ReconRegularTriangulation, FewerThanThreePointsGiveNoTriangles) {
  for (int n = 0; n < 3; ++n) {
    WeightedPoints s;
    for (int i = 0; i < n; ++i) s.add(i, 2.0 * i, 0.1 * i);
    const auto result = regular_triangulation(s.points, s.weights);
    EXPECT_TRUE(result.triangles.empty()) << n;
    EXPECT_TRUE(result.hidden.empty()) << n;
  }
}

TEST(ReconRegularTriangulation, CollinearPointsGiveNoTrianglesButStillHide) {
  WeightedPoints diagonal;
  for (int i = 0; i < 5; ++i) diagonal.add(0.5 * i, 0.5 * i, 0.0);
  auto result = regular_triangulation(diagonal.points, diagonal.weights);
  EXPECT_TRUE(result.triangles.empty());
  EXPECT_TRUE(result.hidden.empty());

  // The middle point's power (x - 1)^2 + 2 is below x^2 only for x > 1.5 and
  // below (x - 2)^2 only for x < 0.5: its power cell is empty.
  WeightedPoints line;
  line.add(0, 0, 0);
  line.add(1, 0, -2);
  line.add(2, 0, 0);
  result = regular_triangulation(line.points, line.weights);
  EXPECT_TRUE(result.triangles.empty());
  EXPECT_EQ(result.hidden, std::vector<int32_t>{1});
}

TEST(ReconRegularTriangulation, LightPointInsideHeavyNeighboursIsHidden) {
  WeightedPoints s;
  s.add(0, 0, -3);  // power 3 + |x|^2 exceeds some corner's power everywhere
  for (auto [x, y] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) s.add(x, y, 0);
  const auto result = regular_triangulation(s.points, s.weights);
  EXPECT_EQ(result.hidden, std::vector<int32_t>{0});
  EXPECT_EQ(result.triangles.size(), 2u * 3u);
  expect_triangulated_hull(s, result);
}

TEST(ReconRegularTriangulation, OfPointsAtOnePositionTheHeaviestStays) {
  WeightedPoints s = make_points(Layout::uniform, 30, 0.0, 21);
  WeightedPoints with_copies = s;
  with_copies.add(s.x(4), s.y(4), -0.01);  // 30: lighter than point 4
  with_copies.add(s.x(9), s.y(9), 0.01);   // 31: heavier than point 9
  with_copies.add(s.x(9), s.y(9), 0.01);   // 32: as heavy as 31, a larger index
  const auto result = regular_triangulation(with_copies.points, with_copies.weights);
  EXPECT_EQ(result.hidden, (std::vector<int32_t>{9, 30, 32}));
  s.weights[9] = 0.01;  // the triangulation of the heaviest copies, 31 standing in for 9
  Triangles expected = split(regular_triangulation(s.points, s.weights).triangles);
  for (auto& t : expected)
    for (int32_t& v : t)
      if (v == 9) v = 31;
  EXPECT_EQ(split(result.triangles), canonical(expected));

  WeightedPoints one_place;
  for (double w : {0.5, 2.0, 2.0, 1.0}) one_place.add(0.25, -0.75, w);
  const auto same = regular_triangulation(one_place.points, one_place.weights);
  EXPECT_TRUE(same.triangles.empty());
  EXPECT_EQ(same.hidden, (std::vector<int32_t>{0, 2, 3}));
}

void expect_error_naming(const WeightedPoints& s, const std::string& needle) {
  try {
    regular_triangulation(s.points, s.weights);
    ADD_FAILURE() << "no error for " << needle;
  } catch (const geograd::Error& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(ReconRegularTriangulation, NonFiniteInputIsAnErrorNamingThePoint) {
  const WeightedPoints s = make_points(Layout::uniform, 8, 1.0, 2);
  WeightedPoints bad = s;
  bad.points[2 * 3] = std::numeric_limits<double>::quiet_NaN();
  expect_error_naming(bad, "point 3 ");
  bad = s;
  bad.points[2 * 6 + 1] = -std::numeric_limits<double>::infinity();
  expect_error_naming(bad, "point 6 ");
  bad = s;
  bad.weights[0] = std::numeric_limits<double>::infinity();
  expect_error_naming(bad, "point 0 ");
  bad = s;
  bad.weights.pop_back();
  expect_error_naming(bad, "16 coordinates for 7 weights");
}

}  // namespace
