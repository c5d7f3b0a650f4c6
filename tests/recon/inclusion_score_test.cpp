// The soft regular triangulation (recon/inclusion_score.h) against its exact oracle,
// CGAL's regular triangulation: on random configurations the triangles whose score
// exceeds 1/2 from all three vertices must be CGAL's, and the scores must approach
// the exact 0/1 membership as the sharpness grows. Plus the candidate rules and the
// behaviour the remesher relies on (scores move the right way under the gradient).
#include "geograd/recon/inclusion_score.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "geograd/autograd/grad_mode.h"
#include "geograd/core/error.h"
#include "geograd/core/random.h"
#include "geograd/ops/ops.h"
#include "geograd/recon/chart_remesh.h"
#include "geograd/recon/regular_triangulation.h"

namespace {

using namespace geograd;
using Triangle = std::array<int32_t, 3>;

struct Config {
  std::string name;
  std::vector<double> points, weights;
};

// n points in [0, 1]^2 with weights up to `wmax` (squared radii; spacing^2 ~ 1/n).
Config uniform(uint64_t seed, int n, double wmax) {
  Rng rng(seed);
  Config c{wmax > 0 ? "random weights" : "uniform", {}, {}};
  for (int i = 0; i < n; ++i) {
    c.points.push_back(rng.uniform());
    c.points.push_back(rng.uniform());
    c.weights.push_back(rng.uniform(0.0, wmax));
  }
  return c;
}

Config clustered(uint64_t seed, int n) {
  Rng rng(seed);
  Config c{"clustered", {}, {}};
  std::vector<std::array<double, 2>> centres(5);
  for (auto& m : centres) m = {rng.uniform(0.2, 0.8), rng.uniform(0.2, 0.8)};
  for (int i = 0; i < n; ++i) {
    const auto& m = centres[i % centres.size()];
    c.points.push_back(m[0] + 0.08 * rng.normal());
    c.points.push_back(m[1] + 0.08 * rng.normal());
    c.weights.push_back(rng.uniform(0.0, 1e-5));
  }
  return c;
}

Config jittered_grid(uint64_t seed, int side) {
  Rng rng(seed);
  Config c{"jittered grid", {}, {}};
  const double h = 1.0 / side;
  for (int r = 0; r < side; ++r)
    for (int q = 0; q < side; ++q) {
      c.points.push_back((q + 0.5 + rng.uniform(-0.25, 0.25)) * h);
      c.points.push_back((r + 0.5 + rng.uniform(-0.25, 0.25)) * h);
      c.weights.push_back(rng.uniform(0.0, 0.05 * h * h));
    }
  return c;
}

// Rings of points on concentric circles, `noise` (relative) off their radius: many
// (nearly) cocircular quadruples.
Config near_cocircular(uint64_t seed, int rings, int per_ring, double noise) {
  Rng rng(seed);
  Config c{"near-cocircular", {}, {}};
  for (int r = 1; r <= rings; ++r)
    for (int k = 0; k < per_ring; ++k) {
      const double a = 2 * M_PI * (k + 0.5 * (r % 2)) / per_ring, rad = 0.5 * r / rings * (1 + noise * rng.normal());
      c.points.push_back(0.5 + rad * std::cos(a));
      c.points.push_back(0.5 + rad * std::sin(a));
      c.weights.push_back(0);
    }
  return c;
}

std::set<Triangle> as_set(const std::vector<int32_t>& flat) {
  std::set<Triangle> s;
  for (size_t f = 0; f + 2 < flat.size(); f += 3) s.insert({flat[f], flat[f + 1], flat[f + 2]});
  return s;
}

struct Agreement {
  double precision = 0, recall = 0;            // of the extracted triangles (score > 1/2 from all three)
  double soft_precision = 0, soft_recall = 0;  // score-weighted
  // precision and recall over the triangles within the method's reach (see within_reach)
  double local_precision = 0, local_recall = 0;
};

// Whether the method can decide triangle t at all. Vertex v tests t against its K
// nearest neighbours only; a point that could invalidate t has negative power at
// t's orthocentre c, so lies within |c - p_v| + sqrt(r^2 + w_max) of p_v (r^2 the
// orthocircle's power). When that is at most the distance to v's K-th neighbour,
// every such point is among the K and v's verdict is exact. Hull slivers and
// triangles bridging the gaps between clusters have orthocircles far larger than
// the neighbourhoods and are out of reach (the method is local by design; in the
// remesher they fall outside the chart's boundary).
bool within_reach(const Config& c, const Triangle& t, const std::vector<double>& kth_distance) {
  using L = long double;
  auto x = [&](int v) { return L(c.points[2 * v]); };
  auto y = [&](int v) { return L(c.points[2 * v + 1]); };
  auto lifted = [&](int v) { return x(v) * x(v) + y(v) * y(v) - c.weights[v]; };
  const L ax = 2 * (x(t[1]) - x(t[0])), ay = 2 * (y(t[1]) - y(t[0])), ar = lifted(t[1]) - lifted(t[0]);
  const L bx = 2 * (x(t[2]) - x(t[0])), by = 2 * (y(t[2]) - y(t[0])), br = lifted(t[2]) - lifted(t[0]);
  const L det = ax * by - ay * bx;
  if (det == 0) return false;
  const L cx = (ar * by - ay * br) / det, cy = (ax * br - ar * bx) / det;
  const L r2 = (cx - x(t[0])) * (cx - x(t[0])) + (cy - y(t[0])) * (cy - y(t[0])) - c.weights[t[0]];
  const double wmax = *std::max_element(c.weights.begin(), c.weights.end());
  for (int v : t) {
    const L to_centre = std::sqrt((cx - x(v)) * (cx - x(v)) + (cy - y(v)) * (cy - y(v)));
    if (to_centre + std::sqrt(std::max<L>(r2, 0) + wmax) > kth_distance[v]) return false;
  }
  return true;
}

Agreement agree(const Config& c, DType dtype, double sharpness, const recon::InclusionOptions& base = {}) {
  const int64_t n = static_cast<int64_t>(c.weights.size());
  const Tensor p = Tensor::from_vector(c.points, Shape{n, 2}).to(dtype);
  const Tensor w = Tensor::from_vector(c.weights, Shape{n}).to(dtype);
  recon::InclusionOptions o = base;
  o.sharpness = sharpness;
  const recon::InclusionCandidates cand = recon::inclusion_candidates(p, w, o);
  const Tensor s = recon::inclusion_score(p, w, cand, o).to(DType::F64);
  const std::set<Triangle> exact = as_set(recon::regular_triangulation(c.points, c.weights).triangles);
  const std::set<Triangle> soft = as_set(recon::soft_triangles(p, s, cand).triangles);

  const int64_t K = cand.neighbours.size(1), T = cand.pairs.size(1);
  const int32_t *nb = cand.neighbours.data<int32_t>(), *pq = cand.pairs.data<int32_t>();
  std::vector<double> kth(static_cast<size_t>(n));
  for (int64_t i = 0; i < n; ++i)
    kth[i] = std::hypot(c.points[2 * nb[i * K + K - 1]] - c.points[2 * i],
                        c.points[2 * nb[i * K + K - 1] + 1] - c.points[2 * i + 1]);
  Agreement a;
  size_t hits = 0, local_soft = 0, local_exact = 0, local_hits = 0;
  for (const Triangle& t : soft) {
    hits += exact.count(t);
    if (within_reach(c, t, kth)) ++local_soft, local_hits += exact.count(t);
  }
  for (const Triangle& t : exact) local_exact += within_reach(c, t, kth);
  a.precision = soft.empty() ? 0 : double(hits) / soft.size();
  a.recall = exact.empty() ? 0 : double(hits) / exact.size();
  a.local_precision = local_soft ? double(local_hits) / local_soft : 0;
  a.local_recall = local_exact ? double(local_hits) / local_exact : 0;
  // Soft: every (vertex, candidate) score, keyed by its triangle in CGAL's form.
  const double* ps = s.data<double>();
  std::map<Triangle, double> score_sum;
  double total = 0, on_exact = 0;
  for (int64_t i = 0; i < n; ++i)
    for (int64_t t = 0; t < T; ++t) {
      const int64_t q = i * T + t;
      if (pq[2 * q] < 0) continue;
      std::array<int32_t, 3> tri{static_cast<int32_t>(i), nb[i * K + pq[2 * q]], nb[i * K + pq[2 * q + 1]]};
      std::sort(tri.begin(), tri.end());
      // CGAL's triangles are counter-clockwise from the smallest index; match either winding.
      const Triangle flipped{tri[0], tri[2], tri[1]};
      const Triangle key = exact.count(tri) ? tri : flipped;
      total += ps[q];
      if (exact.count(key)) on_exact += ps[q], score_sum[key] += ps[q];
    }
  double recall_sum = 0;
  for (const Triangle& t : exact) recall_sum += score_sum.count(t) ? score_sum[t] / 3 : 0;
  a.soft_precision = total > 0 ? on_exact / total : 0;
  a.soft_recall = exact.empty() ? 0 : recall_sum / exact.size();
  return a;
}

std::vector<Config> generic_configs() {
  std::vector<Config> v;
  for (uint64_t seed = 1; seed <= 2; ++seed) {
    v.push_back(uniform(seed, 300, 0));
    v.push_back(uniform(seed + 10, 300, 2e-4));  // weights up to ~ (0.25 spacing)^2 .. 0.06 spacing^2
    v.push_back(clustered(seed + 20, 300));
    v.push_back(jittered_grid(seed + 30, 16));
  }
  return v;
}

TEST(InclusionScore, GenericConfigurationsMatchCgalExactly) {
  for (const Config& c : generic_configs()) {
    const Agreement a = agree(c, DType::F64, 1000);
    EXPECT_EQ(a.local_precision, 1.0) << c.name;
    EXPECT_EQ(a.local_recall, 1.0) << c.name;
    // Out of reach (hull slivers, gaps between clusters): a few per cent at most.
    EXPECT_GE(a.precision, 0.99) << c.name;
    EXPECT_GE(a.recall, 0.97) << c.name;
  }
}

TEST(InclusionScore, Float32AgreesOnGenericConfigurations) {
  for (const Config& c : generic_configs()) {
    const Agreement a = agree(c, DType::F32, 1000);
    EXPECT_GE(a.local_precision, 0.995) << c.name;
    EXPECT_GE(a.local_recall, 0.995) << c.name;
  }
}

// The extraction does not depend on the sharpness (sigmoid(a d) > 1/2 iff d > 0); the
// scores do, and must close on the exact membership as it grows. Prints the table
// docs/results.md quotes.
TEST(InclusionScore, ScoresApproachExactMembershipAsSharpnessGrows) {
  std::vector<Config> configs = generic_configs();
  configs.push_back(near_cocircular(5, 8, 24, 1e-9));
  std::printf("%-16s %8s %9s %7s %10s %11s %10s %9s\n", "config", "alpha", "precision", "recall", "soft prec",
              "soft recall", "local prec", "local rec");
  for (const Config& c : configs) {
    double last_precision = 0, last_recall = 0;
    for (double alpha : {100.0, 1000.0, 10000.0}) {
      const Agreement a = agree(c, DType::F64, alpha);
      std::printf("%-16s %8.0f %9.4f %7.4f %10.4f %11.4f %10.4f %9.4f\n", c.name.c_str(), alpha, a.precision,
                  a.recall, a.soft_precision, a.soft_recall, a.local_precision, a.local_recall);
      EXPECT_GE(a.soft_precision, last_precision - 1e-9) << c.name << " alpha " << alpha;
      EXPECT_GE(a.soft_recall, last_recall - 1e-9) << c.name << " alpha " << alpha;
      last_precision = a.soft_precision, last_recall = a.soft_recall;
    }
    // Near-cocircular sets have many reduced-cell distances of ~1e-10: their scores
    // stay near 1/2 at any sharpness one would train with.
    if (c.name == "near-cocircular") continue;
    EXPECT_GE(last_recall, 0.97) << c.name;
    EXPECT_GE(last_precision, 0.97) << c.name;
  }
}

// Near-cocircular quadruples are where the soft method and CGAL may part. Four points
// on one circle have two Delaunay triangulations of their quadrilateral; CGAL picks
// one with exact predicates and symbolic perturbation, while each vertex of the soft
// method decides from a reduced-cell distance that is then ~0 and its sign a matter
// of rounding. Measured on 8 rings x 24 points: a relative radius noise down to 1e-12
// is still resolved exactly (distances ~1e-12 against rounding ~1e-16); at 1e-15 and
// at exact cocircularity about 1.5% of CGAL's triangles are lost (vertices of a tied
// quadrilateral disagree on its diagonal, so neither triangle is found from all three)
// and none is invented (precision stays 1).
TEST(InclusionScore, CocircularTiesOnlyLoseTriangles) {
  for (double noise : {1e-6, 1e-9, 1e-12, 1e-15, 0.0}) {
    const Config c = near_cocircular(5, 8, 24, noise);
    const Agreement a = agree(c, DType::F64, 1000);
    std::printf("near-cocircular (8 rings x 24, noise %g): precision %.4f recall %.4f, within reach %.4f %.4f\n",
                noise, a.precision, a.recall, a.local_precision, a.local_recall);
    EXPECT_EQ(a.local_precision, 1.0) << noise;
    if (noise >= 1e-12) EXPECT_EQ(a.local_recall, 1.0) << noise;
    EXPECT_GE(a.local_recall, 0.97) << noise;
  }
}

TEST(InclusionScore, FewNeighboursLoseTrianglesManyDoNot) {
  const Config c = uniform(4, 300, 2e-4);
  recon::InclusionOptions few;
  few.neighbours = 4, few.candidates = 6;
  EXPECT_LT(agree(c, DType::F64, 1000, few).recall, 0.9);
  // The remesher's budget (recon::chart_inclusion_options) on the blue-noise-like
  // point sets it sees: exact within reach.
  const recon::InclusionOptions lean = recon::chart_inclusion_options();
  for (const Config& g : {jittered_grid(7, 16), jittered_grid(8, 12)}) {
    const Agreement a = agree(g, DType::F64, 1000, lean);
    EXPECT_EQ(a.local_precision, 1.0);
    EXPECT_EQ(a.local_recall, 1.0);
    EXPECT_GE(a.recall, 0.9);  // the rest: slivers along the hull
  }
}

TEST(InclusionScore, CandidatesAreDistinctPairsOfOtherPoints) {
  const Config c = uniform(6, 50, 1e-4);
  const Tensor p = Tensor::from_vector(c.points, Shape{50, 2}), w = Tensor::from_vector(c.weights, Shape{50});
  recon::InclusionOptions o;
  o.neighbours = 10, o.candidates = 30;
  const recon::InclusionCandidates cand = recon::inclusion_candidates(p, w, o);
  ASSERT_EQ(cand.neighbours.shape(), (Shape{50, 10}));
  ASSERT_EQ(cand.pairs.shape(), (Shape{50, 30, 2}));
  const int32_t *nb = cand.neighbours.data<int32_t>(), *pq = cand.pairs.data<int32_t>();
  for (int i = 0; i < 50; ++i) {
    std::set<int32_t> others(nb + 10 * i, nb + 10 * i + 10);
    EXPECT_EQ(others.size(), 10u);
    EXPECT_FALSE(others.count(i));
    std::set<std::pair<int32_t, int32_t>> seen;
    for (int t = 0; t < 30; ++t) {
      const int32_t a = pq[60 * i + 2 * t], b = pq[60 * i + 2 * t + 1];
      ASSERT_TRUE(a >= 0 && a < b && b < 10) << i << " " << t;
      EXPECT_TRUE(seen.insert({a, b}).second);
    }
  }
  // More candidates than pairs: T shrinks to K (K - 1) / 2.
  o.candidates = 1000;
  EXPECT_EQ(recon::inclusion_candidates(p, w, o).pairs.size(1), 45);
}

TEST(InclusionScore, RefusesBadInput) {
  const Tensor two = Tensor::zeros({2, 2}, DType::F64), w2 = Tensor::zeros({2}, DType::F64);
  EXPECT_THROW(recon::inclusion_candidates(two, w2), Error);
  Tensor p = Tensor::uniform({5, 2}, 0, 1, DType::F64);
  p.data<double>()[3] = NAN;
  EXPECT_THROW(recon::inclusion_candidates(p, Tensor::zeros({5}, DType::F64)), Error);
  EXPECT_THROW(recon::inclusion_candidates(Tensor::zeros({5, 3}, DType::F64), Tensor::zeros({5}, DType::F64)), Error);
}

// One gradient step on the score of a triangle that is not (yet) in the
// triangulation raises it: the gradient points towards membership.
TEST(InclusionScore, GradientStepRaisesATargetScore) {
  const Config c = jittered_grid(9, 5);
  Tensor p = Tensor::from_vector(c.points, Shape{25, 2}), w = Tensor::from_vector(c.weights, Shape{25});
  recon::InclusionOptions o;
  o.neighbours = 12, o.candidates = 40, o.sharpness = 30, o.clip = 1e9;
  const recon::InclusionCandidates cand = recon::inclusion_candidates(p, w, o);
  // The candidate of point 12 (the centre) with the highest score below 1/2.
  Tensor s0 = recon::inclusion_score(p, w, cand, o);
  int64_t target = -1;
  for (int64_t t = 0; t < 40; ++t) {
    const double v = s0.data<double>()[12 * 40 + t];
    if (v < 0.5 && (target < 0 || v > s0.data<double>()[12 * 40 + target])) target = t;
  }
  ASSERT_GE(target, 0);
  p.set_requires_grad(), w.set_requires_grad();
  Tensor s = recon::inclusion_score(p, w, cand, o);
  Tensor mask = Tensor::zeros({25, 40}, DType::F64);
  mask.data<double>()[12 * 40 + target] = 1;
  sum(s * mask).backward();
  Tensor p2 = p.detach().clone(), w2 = w.detach().clone();
  for (int64_t i = 0; i < 50; ++i) p2.data<double>()[i] += 1e-3 * p.grad().data<double>()[i];
  for (int64_t i = 0; i < 25; ++i) w2.data<double>()[i] += 1e-3 * w.grad().data<double>()[i];
  const Tensor s1 = recon::inclusion_score(p2, w2, cand, o);
  EXPECT_GT(s1.data<double>()[12 * 40 + target], s0.data<double>()[12 * 40 + target]);
}

// A pair of -1 (no candidate) and a pair of parallel bisectors give the far-away
// vertex and a distance of -1e6 (score 0), with no gradient; a neighbour at the
// centre's own position constrains nothing.
TEST(InclusionScore, SentinelsScoreZeroWithoutGradient) {
  Tensor h = Tensor::from_vector<double>({1, 0, -0.5, 1, 0, -0.7, 0, 1, -0.5}, Shape{1, 3, 3});
  h.set_requires_grad();
  const Tensor pairs = Tensor::from_vector<int32_t>({0, 1, -1, -1, 0, 2}, Shape{1, 3, 2});
  const Tensor v = recon::power_vertices(h, pairs);
  EXPECT_EQ(v.data<double>()[0], 1e7);  // parallel
  EXPECT_EQ(v.data<double>()[2], 1e7);  // no candidate
  EXPECT_NEAR(v.data<double>()[4], 0.5, 1e-15);
  EXPECT_NEAR(v.data<double>()[5], 0.5, 1e-15);
  const Tensor d = recon::reduced_cell_distance(v, h, pairs);
  EXPECT_EQ(d.data<double>()[0], -1e6);
  EXPECT_EQ(d.data<double>()[1], -1e6);
  EXPECT_NEAR(d.data<double>()[2], 0.2, 1e-15);  // -(0.5 - 0.7): inside the second plane
  sum(d).backward();
  const double* g = h.grad().data<double>();
  EXPECT_EQ(g[3], -0.5);  // the minimising half-plane (l = 1) takes -(x, y, 1)
  EXPECT_EQ(g[5], -1.0);

  const Tensor p = Tensor::from_vector<double>({0, 0, 0, 0, 1, 0}, Shape{3, 2});
  const Tensor planes = recon::power_bisectors(p, Tensor::zeros({3}, DType::F64),
                                               Tensor::from_vector<int32_t>({1, 2, 0, 2, 0, 1}, Shape{3, 2}));
  EXPECT_EQ(planes.data<double>()[2], -1e10);  // point 1 sits on point 0
  EXPECT_EQ(planes.data<double>()[3], 1.0);    // towards point 2
  EXPECT_EQ(planes.data<double>()[5], -0.5);   // halfway
}

TEST(BackwardClip, ScalesTheWholeGradientToTheBound) {
  Tensor x = Tensor::from_vector<double>({1, 2, 3, 4}, Shape{4});
  x.set_requires_grad();
  sum(clip_backward_norm(x, 0.5) * Tensor::from_vector<double>({3, 0, 4, 0}, Shape{4})).backward();
  const double* g = x.grad().data<double>();
  EXPECT_NEAR(g[0], 0.3, 1e-12);  // (3, 0, 4, 0) has norm 5: scaled by 0.1
  EXPECT_NEAR(g[2], 0.4, 1e-12);
  EXPECT_EQ(g[1], 0.0);
  Tensor y = Tensor::from_vector<double>({1, 2}, Shape{2});
  y.set_requires_grad();
  sum(clip_backward_norm(y, 10) * 2.0).backward();  // norm 2.83 < 10: untouched
  EXPECT_EQ(y.grad().data<double>()[0], 2.0);
  EXPECT_THROW(clip_backward_norm(y, 0), Error);
}

}  // namespace
