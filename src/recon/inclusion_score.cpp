// The soft regular triangulation around the ops: which triangles each point scores
// (chosen without gradient), the scoring chain, and the extraction of the triangles
// a score admits.
#include "geograd/recon/inclusion_score.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include "geograd/autograd/grad_mode.h"
#include "geograd/core/parallel.h"
#include "geograd/ops/backward_clip.h"
#include "geograd/ops/elementwise.h"
#include "geograd/points/knn.h"

namespace geograd::recon {
namespace {

std::vector<double> as_doubles(const Tensor& t) { return t.to(DType::F64).to_vector<double>(); }

// i's K nearest other points, nearest first. The search asks for K + 1 so that i
// itself (distance 0, but perhaps behind duplicates of smaller index) can be dropped.
std::vector<int32_t> nearest_others(const Tensor& points, int64_t K) {
  const int64_t n = points.size(0);
  const Tensor found = points::knn(points.to(DType::F64), static_cast<int>(K + 1));
  const int32_t* f = found.data<int32_t>();
  std::vector<int32_t> out(static_cast<size_t>(n * K));
  for (int64_t i = 0; i < n; ++i) {
    int64_t w = 0;
    for (int64_t k = 0; k <= K && w < K; ++k)
      if (f[i * (K + 1) + k] != i || k == K) out[i * K + w++] = f[i * (K + 1) + k];
  }
  return out;
}

struct Candidate {
  double distance2;
  int32_t a, b;
  bool operator<(const Candidate& o) const {
    return std::tie(distance2, a, b) < std::tie(o.distance2, o.a, o.b);
  }
};

// The T pairs of point i's neighbours whose power vertices lie nearest p_i, T / 4
// per quadrant first.
// h: point i's K half-planes, K x 3 (its rows of power_bisectors).
void choose_pairs(const double* h, int64_t K, int64_t T, int32_t* out) {
  std::array<std::vector<Candidate>, 4> quadrant;
  for (int64_t a = 0; a < K; ++a)
    for (int64_t b = a + 1; b < K; ++b) {
      const double *ha = h + 3 * a, *hb = h + 3 * b;
      const double z = ha[0] * hb[1] - ha[1] * hb[0];
      if (std::abs(z) < 1e-6) continue;  // parallel bisectors: PowerVertices' sentinel
      const double x = (ha[1] * hb[2] - ha[2] * hb[1]) / z, y = (ha[2] * hb[0] - ha[0] * hb[2]) / z;
      quadrant[(x < 0 ? 2 : 0) + (y < 0 ? 1 : 0)].push_back(
          {x * x + y * y, static_cast<int32_t>(a), static_cast<int32_t>(b)});
    }
  std::vector<Candidate> chosen, rest;
  for (auto& q : quadrant) {
    std::sort(q.begin(), q.end());
    const size_t take = std::min(q.size(), static_cast<size_t>(T / 4));
    chosen.insert(chosen.end(), q.begin(), q.begin() + static_cast<std::ptrdiff_t>(take));
    rest.insert(rest.end(), q.begin() + static_cast<std::ptrdiff_t>(take), q.end());
  }
  std::sort(rest.begin(), rest.end());
  for (size_t r = 0; r < rest.size() && chosen.size() < static_cast<size_t>(T); ++r) chosen.push_back(rest[r]);
  for (int64_t t = 0; t < T; ++t) {
    const bool filled = t < static_cast<int64_t>(chosen.size());
    out[2 * t] = filled ? chosen[t].a : -1;
    out[2 * t + 1] = filled ? chosen[t].b : -1;
  }
}

}  // namespace

InclusionCandidates inclusion_candidates(const Tensor& points, const Tensor& weights, const InclusionOptions& options) {
  GEOGRAD_CHECK_SHAPE(points.defined() && points.dim() == 2 && points.size(1) == 2,
                      "inclusion_candidates: points must be (n, 2), got ",
                      points.defined() ? points.shape().str() : "undefined");
  const int64_t n = points.size(0);
  GEOGRAD_CHECK_SHAPE(weights.defined() && weights.dim() == 1 && weights.size(0) == n,
                      "inclusion_candidates: weights must be (", n, "), got ",
                      weights.defined() ? weights.shape().str() : "undefined");
  GEOGRAD_CHECK(n >= 3, "inclusion_candidates: ", n, " points; a triangle needs 3");
  GEOGRAD_CHECK(options.neighbours >= 2 && options.candidates >= 1, "inclusion_candidates: ", options.neighbours,
                " neighbours and ", options.candidates, " candidates; at least 2 and 1 are needed");
  const std::vector<double> p = as_doubles(points), w = as_doubles(weights);
  for (int64_t i = 0; i < n; ++i)
    GEOGRAD_CHECK(std::isfinite(p[2 * i]) && std::isfinite(p[2 * i + 1]) && std::isfinite(w[i]),
                  "inclusion_candidates: point ", i, " is not finite (x ", p[2 * i], ", y ", p[2 * i + 1], ", weight ",
                  w[i], ")");
  const int64_t K = std::min<int64_t>(options.neighbours, n - 1);
  const int64_t T = std::min<int64_t>(options.candidates, K * (K - 1) / 2);
  const std::vector<int32_t> nb = nearest_others(points, K);
  InclusionCandidates out;
  out.neighbours = Tensor::from_vector(nb, Shape{n, K});
  Tensor half_planes;
  {
    NoGradGuard no_grad;
    half_planes = power_bisectors(Tensor::from_vector(p, Shape{n, 2}), Tensor::from_vector(w, Shape{n}), out.neighbours);
  }
  const double* h = half_planes.data<double>();
  out.pairs = Tensor::empty(Shape{n, T, 2}, DType::I32);
  int32_t* pq = out.pairs.data<int32_t>();
  parallel_for(n, 8, [&](int64_t i0, int64_t i1) {
    for (int64_t i = i0; i < i1; ++i) choose_pairs(h + 3 * i * K, K, T, pq + 2 * i * T);
  });
  return out;
}

Tensor inclusion_score(const Tensor& points, const Tensor& weights, const InclusionCandidates& candidates,
                       const InclusionOptions& options) {
  GEOGRAD_CHECK(options.sharpness > 0 && options.clip > 0, "inclusion_score: sharpness ", options.sharpness,
                " and clip ", options.clip, " must be positive");
  const Tensor h = clip_backward_norm(power_bisectors(points, weights, candidates.neighbours), options.clip);
  const Tensor v = clip_backward_norm(power_vertices(h, candidates.pairs), options.clip);
  const Tensor d = clip_backward_norm(reduced_cell_distance(v, h, candidates.pairs), options.clip);
  return sigmoid(d * options.sharpness);
}

SoftTriangles soft_triangles(const Tensor& points, const Tensor& scores, const InclusionCandidates& candidates,
                             double threshold) {
  const int64_t n = candidates.neighbours.size(0), K = candidates.neighbours.size(1), T = candidates.pairs.size(1);
  GEOGRAD_CHECK_SHAPE(scores.defined() && scores.shape() == (Shape{n, T}), "soft_triangles: scores must be (", n, ", ",
                      T, "), got ", scores.defined() ? scores.shape().str() : "undefined");
  GEOGRAD_CHECK_SHAPE(points.defined() && points.shape() == (Shape{n, 2}), "soft_triangles: points must be (", n,
                      ", 2), got ", points.defined() ? points.shape().str() : "undefined");
  const std::vector<double> p = as_doubles(points), s = as_doubles(scores);
  const int32_t *nb = candidates.neighbours.data<int32_t>(), *pq = candidates.pairs.data<int32_t>();
  // Every (triangle, score) a vertex admits; a triangle found from all three vertices stays.
  std::vector<std::pair<std::array<int32_t, 3>, double>> found;
  for (int64_t i = 0; i < n; ++i)
    for (int64_t t = 0; t < T; ++t) {
      const int64_t q = i * T + t;
      if (pq[2 * q] < 0 || !(s[q] > threshold)) continue;
      std::array<int32_t, 3> tri{static_cast<int32_t>(i), nb[i * K + pq[2 * q]], nb[i * K + pq[2 * q + 1]]};
      std::sort(tri.begin(), tri.end());
      found.emplace_back(tri, s[q]);
    }
  std::sort(found.begin(), found.end());
  std::vector<std::pair<std::array<int32_t, 3>, double>> kept;
  for (size_t a = 0; a < found.size();) {
    size_t b = a;
    double sum = 0;
    while (b < found.size() && found[b].first == found[a].first) sum += found[b++].second;
    if (b - a == 3) {
      std::array<int32_t, 3> tri = found[a].first;
      const double cross = (p[2 * tri[1]] - p[2 * tri[0]]) * (p[2 * tri[2] + 1] - p[2 * tri[0] + 1]) -
                           (p[2 * tri[1] + 1] - p[2 * tri[0] + 1]) * (p[2 * tri[2]] - p[2 * tri[0]]);
      if (cross < 0) std::swap(tri[1], tri[2]);
      kept.emplace_back(tri, sum / 3);
    }
    a = b;
  }
  std::sort(kept.begin(), kept.end());
  SoftTriangles out;
  for (const auto& [tri, score] : kept) {
    out.triangles.insert(out.triangles.end(), tri.begin(), tri.end());
    out.scores.push_back(score);
  }
  return out;
}

}  // namespace geograd::recon
