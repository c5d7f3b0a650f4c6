// One chart's differentiable remesh (see recon/chart_remesh.h): resample, optimise,
// extract.
#include "geograd/recon/chart_remesh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <utility>

#include "geograd/autograd/grad_mode.h"
#include "geograd/core/error.h"
#include "geograd/core/random.h"
#include "geograd/ops/activation.h"
#include "geograd/ops/ops.h"
#include "geograd/optim/adam.h"
#include "geograd/recon/constrained_triangulation.h"
#include "geograd/recon/inclusion_score.h"
#include "geograd/recon/lift.h"
#include "geograd/recon/polygon.h"
#include "geograd/recon/regular_triangulation.h"
#include "geograd/recon/triangle_shape.h"
#include "geograd/recon/uv_locate.h"

namespace geograd::recon {
namespace {

constexpr double kSharpness = 10;       // per edge length
constexpr double kRepulsionRange = 0.8; // edge lengths
constexpr double kLearningRate = 0.01;  // edge lengths per step
constexpr double kMaxWeight = 0.5;      // squared edge lengths: a weight cannot hide a neighbour
constexpr double kEquilateral2 = 0.8660254037844386;  // twice the area of the unit equilateral triangle
// The alignment loss (in [-1, 0]) beside area + angle (each ~1 at the start): on
// spot at 2,000 vertices 5 lowers the mean edge-to-direction angle from 15 to 12
// degrees at the same share of good angles; 20 reaches 9.5 degrees but costs 3%.
constexpr double kAlignWeight = 5;
constexpr double kAlignSoftness = 50;   // the soft maximum's inverse temperature on dot products in [-1, 1]

double cross2(double ax, double ay, double bx, double by) { return ax * by - ay * bx; }

std::vector<double> values(const Tensor& t) { return t.to(DType::F64).to_vector<double>(); }

// The first b points: the chart's boundary polygon.
std::vector<double> first_points(const std::vector<double>& uv, int64_t b) {
  return std::vector<double>(uv.begin(), uv.begin() + 2 * b);
}

// What the fields of the chart's mesh say at some points (constants for the loss).
struct PointFields {
  std::vector<double> edge;        // n: local edge length (in target edges)
  std::vector<double> direction;   // n x 3: the principal direction of the nearest mesh vertex (signs do not
                                   // average, so none is interpolated); empty without alignment
  std::vector<double> anisotropy;  // n, likewise
};

// The chart's UV mesh: where a UV point lies, what it lifts to, the local
// scale of the parameterisation, and the per-vertex fields.
struct ChartMesh {
  UvLocator locator;
  Tensor uv, xyz, triangles;  // (m, 2), (m, 3), int32 (f, 3): the lift's constants
  std::vector<double> scale;  // per face: sqrt(3-D area / UV area)
  const ChartDomain& domain;

  explicit ChartMesh(const ChartDomain& d)
      : locator(d.uv, d.faces),
        uv(Tensor::from_vector(d.uv, Shape{static_cast<int64_t>(d.uv.size() / 2), 2})),
        xyz(Tensor::from_vector(d.xyz, Shape{static_cast<int64_t>(d.xyz.size() / 3), 3})),
        triangles(Tensor::from_vector(d.faces, Shape{static_cast<int64_t>(d.faces.size() / 3), 3})),
        domain(d) {
    for (size_t t = 0; t < d.faces.size(); t += 3) {
      const int32_t a = d.faces[t], b = d.faces[t + 1], c = d.faces[t + 2];
      const double twice_uv = cross2(d.uv[2 * b] - d.uv[2 * a], d.uv[2 * b + 1] - d.uv[2 * a + 1],
                                     d.uv[2 * c] - d.uv[2 * a], d.uv[2 * c + 1] - d.uv[2 * a + 1]);
      GEOGRAD_CHECK(twice_uv > 0, "remesh_chart: UV face ", t / 3, " is flipped or degenerate (signed area ",
                    twice_uv / 2, ")");
      double e1[3], e2[3];
      for (int k = 0; k < 3; ++k) e1[k] = d.xyz[3 * b + k] - d.xyz[3 * a + k], e2[k] = d.xyz[3 * c + k] - d.xyz[3 * a + k];
      const double nx = e1[1] * e2[2] - e1[2] * e2[1], ny = e1[2] * e2[0] - e1[0] * e2[2], nz = e1[0] * e2[1] - e1[1] * e2[0];
      scale.push_back(std::sqrt(std::sqrt(nx * nx + ny * ny + nz * nz) / twice_uv));
    }
  }

  int32_t face_of(double x, double y) const { return locator.locate({x, y}).face[0]; }
  bool aligned() const { return !domain.direction.empty(); }

  PointFields fields_at(const std::vector<double>& points) const {
    const UvLocation at = locator.locate(points);
    PointFields out;
    for (size_t i = 0; i < at.face.size(); ++i) {
      const int32_t* corner = &domain.faces[3 * static_cast<size_t>(at.face[i])];
      const double* b = &at.bary[3 * i];
      double edge = 0;
      for (int k = 0; k < 3; ++k) edge += b[k] * (domain.edge_scale.empty() ? 1.0 : domain.edge_scale[corner[k]]);
      out.edge.push_back(edge);
      if (!aligned()) continue;
      const int32_t nearest = corner[std::max_element(b, b + 3) - b];
      out.direction.insert(out.direction.end(), domain.direction.begin() + 3 * nearest,
                           domain.direction.begin() + 3 * nearest + 3);
      out.anisotropy.push_back(domain.anisotropy[nearest]);
    }
    return out;
  }
  Tensor faces_of(const Tensor& points) const {
    return Tensor::from_vector(locator.locate(values(points)).face, Shape{points.size(0)});
  }
  Tensor lift_points(const Tensor& points, const Tensor& faces) const {
    return lift(points, xyz, uv, triangles, faces);
  }
};

// Interior samples by dart throwing: at least 0.78 local edge lengths apart (the
// density of an equilateral mesh of unit edges, for random sequential packing) and
// 0.6 from the boundary. Local: the size field over the parameterisation's scale.
std::vector<double> seed_interior(const std::vector<double>& poly, const ChartMesh& chart, uint64_t seed) {
  const int64_t b = static_cast<int64_t>(poly.size() / 2);
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  for (int64_t i = 0; i < b; ++i) {
    x0 = std::min(x0, poly[2 * i]), x1 = std::max(x1, poly[2 * i]);
    y0 = std::min(y0, poly[2 * i + 1]), y1 = std::max(y1, poly[2 * i + 1]);
  }
  double smallest = 1;
  for (double e : chart.domain.edge_scale) smallest = std::min(smallest, e);
  Rng rng(seed);
  std::vector<double> pts;
  const int64_t attempts = static_cast<int64_t>(60 * (x1 - x0 + 1) * (y1 - y0 + 1) / (smallest * smallest)) + 100;
  // Uniform grid of cell 0.5 for the neighbour test.
  const double cell = 0.5;
  const int64_t gx = static_cast<int64_t>((x1 - x0) / cell) + 1, gy = static_cast<int64_t>((y1 - y0) / cell) + 1;
  std::vector<std::vector<int32_t>> grid(static_cast<size_t>(gx * gy));
  for (int64_t a = 0; a < attempts; ++a) {
    const double x = rng.uniform(x0, x1), y = rng.uniform(y0, y1);
    if (!polygon_contains(poly, x, y)) continue;
    const double edge = chart.fields_at({x, y}).edge[0], r = 0.78 * edge / chart.scale[chart.face_of(x, y)];
    bool ok = true;
    for (int64_t i = 0; i < b && ok; ++i) {
      const int64_t j = (i + 1) % b;
      ok = segment_distance(x, y, poly[2 * i], poly[2 * i + 1], poly[2 * j], poly[2 * j + 1]) >= 0.6 * edge;
    }
    const int64_t cx = static_cast<int64_t>((x - x0) / cell), cy = static_cast<int64_t>((y - y0) / cell);
    const int64_t reach = static_cast<int64_t>(std::ceil(r / cell));
    for (int64_t qy = std::max<int64_t>(0, cy - reach); ok && qy <= std::min(gy - 1, cy + reach); ++qy)
      for (int64_t qx = std::max<int64_t>(0, cx - reach); ok && qx <= std::min(gx - 1, cx + reach); ++qx)
        for (int32_t p : grid[qy * gx + qx])
          if (std::hypot(pts[2 * p] - x, pts[2 * p + 1] - y) < r) { ok = false; break; }
    if (!ok) continue;
    grid[cy * gx + cx].push_back(static_cast<int32_t>(pts.size() / 2));
    pts.push_back(x), pts.push_back(y);
  }
  return pts;
}

// What the optimisation needs refreshed every few steps: candidates, faces, and the
// nearest boundary edge of each interior point.
struct Frame {
  InclusionCandidates candidates;
  Tensor corners;                  // int32 (n T, 3): the candidate triangles' vertices
  Tensor faces;                    // int32 (n): each point's UV face
  Tensor edge_a, edge_normal;      // (m_interior, 2): nearest boundary edge's start and inward normal
  Tensor target_area;              // (n T): twice the equilateral area at the mean local edge of the corners
  Tensor interior_edge;            // (m_interior): the local edge length at each interior point
  Tensor ends[3];                  // int32 (n T) each: the candidate triangles' corners one by one (alignment)
  Tensor direction;                // (n T, 3): the principal direction at each candidate's first corner
  Tensor anisotropy;               // (n)
};

Frame make_frame(const std::vector<double>& p, const std::vector<double>& w, int64_t b, const ChartMesh& chart,
                 const std::vector<double>& poly) {
  const int64_t n = static_cast<int64_t>(w.size());
  Frame f;
  f.candidates = inclusion_candidates(Tensor::from_vector(p, Shape{n, 2}), Tensor::from_vector(w, Shape{n}),
                                      chart_inclusion_options());
  const int64_t K = f.candidates.neighbours.size(1), T = f.candidates.pairs.size(1);
  const int32_t *nb = f.candidates.neighbours.data<int32_t>(), *pq = f.candidates.pairs.data<int32_t>();
  std::vector<int32_t> corners(3 * n * T);
  for (int64_t i = 0; i < n; ++i)
    for (int64_t t = 0; t < T; ++t) {
      const int64_t q = i * T + t;
      corners[3 * q] = static_cast<int32_t>(i);  // no candidate (-1): the point three times, score 0
      corners[3 * q + 1] = pq[2 * q] < 0 ? corners[3 * q] : nb[i * K + pq[2 * q]];
      corners[3 * q + 2] = pq[2 * q] < 0 ? corners[3 * q] : nb[i * K + pq[2 * q + 1]];
    }
  f.corners = Tensor::from_vector(corners, Shape{n * T, 3});
  f.faces = Tensor::from_vector(chart.locator.locate(p).face, Shape{n});
  const PointFields fields = chart.fields_at(p);
  std::vector<double> target(static_cast<size_t>(n * T));
  for (int64_t q = 0; q < n * T; ++q) {
    const double e = (fields.edge[corners[3 * q]] + fields.edge[corners[3 * q + 1]] + fields.edge[corners[3 * q + 2]]) / 3;
    target[q] = kEquilateral2 * e * e;
  }
  f.target_area = Tensor::from_vector(target, Shape{n * T});
  f.interior_edge = Tensor::from_vector(std::vector<double>(fields.edge.begin() + b, fields.edge.end()), Shape{n - b});
  if (chart.aligned()) {
    std::vector<int32_t> ends[3];
    std::vector<double> direction;
    for (int64_t q = 0; q < n * T; ++q) {
      for (int k = 0; k < 3; ++k) ends[k].push_back(corners[3 * q + k]);
      direction.insert(direction.end(), fields.direction.begin() + 3 * corners[3 * q],
                       fields.direction.begin() + 3 * corners[3 * q] + 3);
    }
    for (int k = 0; k < 3; ++k) f.ends[k] = Tensor::from_vector(ends[k], Shape{n * T});
    f.direction = Tensor::from_vector(direction, Shape{n * T, 3});
    f.anisotropy = Tensor::from_vector(fields.anisotropy, Shape{n});
  }
  std::vector<double> ea, en;
  for (int64_t i = b; i < n; ++i) {
    int64_t best = 0;
    double best_d = INFINITY;
    for (int64_t e = 0; e < b; ++e) {
      const int64_t e1 = (e + 1) % b;
      const double d = segment_distance(p[2 * i], p[2 * i + 1], poly[2 * e], poly[2 * e + 1], poly[2 * e1],
                                        poly[2 * e1 + 1]);
      if (d < best_d) best_d = d, best = e;
    }
    const int64_t e1 = (best + 1) % b;
    const double dx = poly[2 * e1] - poly[2 * best], dy = poly[2 * e1 + 1] - poly[2 * best + 1];
    const double len = std::max(std::hypot(dx, dy), 1e-12);
    ea.push_back(poly[2 * best]), ea.push_back(poly[2 * best + 1]);
    en.push_back(-dy / len), en.push_back(dx / len);
  }
  f.edge_a = Tensor::from_vector(ea, Shape{n - b, 2});
  f.edge_normal = Tensor::from_vector(en, Shape{n - b, 2});
  return f;
}

Tensor column(const Tensor& x, int64_t c) { return slice(x, 1, c, c + 1); }

// A soft maximum along dim 1: log sum exp(k x) / k (at least the maximum, at most
// log(count) / k above it).
Tensor soft_max(const Tensor& x, double k) {
  const Tensor z = x * k, top = detached_max(z, 1);
  return reshape(top + log(sum(exp(z - top), {1}, true)), {-1}) / k;
}

Tensor unit_rows(const Tensor& v) { return v / sqrt(sum(square(v), {1}, true) + 1e-12); }

// The alignment loss (see recon/chart_remesh.h): per point, minus half the soft
// maxima of +-(score x cos) over the edges from it of its candidate triangles to the
// direction, the anisotropy-weighted mean over points.
Tensor alignment_loss(const Tensor& xyz, const Tensor& score, const Frame& f) {
  const int64_t n = f.anisotropy.size(0);
  const Tensor a = index_select(xyz, 0, f.ends[0]);
  auto cosines = [&](int k) {
    return reshape(score * sum(unit_rows(index_select(xyz, 0, f.ends[k]) - a) * f.direction, {1}), {n, -1});
  };
  const Tensor d = concat({cosines(1), cosines(2)}, 1);
  const Tensor per_point = (soft_max(d, kAlignSoftness) + soft_max(-d, kAlignSoftness)) * -0.5;
  return sum(per_point * f.anisotropy) / (sum(f.anisotropy) + 1e-9);
}

// The method's losses on the lifted soft triangles (lengths in target edges):
// area against the unit equilateral triangle's, angles against 60 degrees (through
// | |cos| - 1/2 |), each weighted by the score; and the repulsion of interior points
// from their nearest boundary edge.
Tensor chart_loss(const Tensor& points, const Tensor& weights, const Frame& f, const ChartMesh& chart, int64_t b) {
  const Tensor s =
      reshape(inclusion_score(points, clamp(abs(weights), 0, kMaxWeight), f.candidates, chart_inclusion_options()), {-1});
  const Tensor xyz = chart.lift_points(points, f.faces);
  const Tensor shape = triangle_shape(xyz, f.corners);
  const Tensor area2 = reshape(column(shape, 0), {-1});
  const Tensor angle = sum(abs(abs(slice(shape, 1, 1, 4)) - 0.5), {1});
  const Tensor norm = sum(s) + 1e-9;
  // Relative to the local target, in the units of the unit triangle's (the plain
  // squared difference where the target is uniform).
  const Tensor area_loss = sum(s * square(area2 / f.target_area - 1.0)) * (kEquilateral2 * kEquilateral2) / norm;
  const Tensor angle_loss = sum(s * angle) / norm;
  Tensor total = area_loss + angle_loss;
  if (chart.aligned()) total = total + kAlignWeight * alignment_loss(xyz, s, f);
  if (points.size(0) > b) {
    const Tensor interior = slice(points, 0, b, points.size(0));
    const Tensor d = sum((interior - f.edge_a) * f.edge_normal, {1}) / f.interior_edge;
    total = total + 10.0 * mean(exp(kRepulsionRange - clamp_max(d, kRepulsionRange)) - 1.0);
  }
  return total;
}

std::vector<int32_t> inside_faces(const std::vector<int32_t>& tris, const std::vector<double>& p,
                                  const std::vector<double>& poly) {
  std::vector<int32_t> out;
  for (size_t t = 0; t + 2 < tris.size(); t += 3) {
    const double x = (p[2 * tris[t]] + p[2 * tris[t + 1]] + p[2 * tris[t + 2]]) / 3;
    const double y = (p[2 * tris[t] + 1] + p[2 * tris[t + 1] + 1] + p[2 * tris[t + 2] + 1]) / 3;
    if (polygon_contains(poly, x, y)) out.insert(out.end(), tris.begin() + t, tris.begin() + t + 3);
  }
  return out;
}

}  // namespace

InclusionOptions chart_inclusion_options() {
  InclusionOptions o;
  o.neighbours = 16, o.candidates = 48, o.sharpness = kSharpness;
  return o;
}

std::string check_tiling(const std::vector<double>& uv, int64_t b, const std::vector<int32_t>& faces) {
  const int64_t n = static_cast<int64_t>(uv.size() / 2);
  for (int32_t v : faces)
    if (v < 0 || v >= n) return "a face names point " + std::to_string(v) + " of " + std::to_string(n);
  std::map<std::pair<int32_t, int32_t>, int> directed;
  double area = 0;
  for (size_t t = 0; t + 2 < faces.size(); t += 3) {
    const int32_t a = faces[t], c = faces[t + 2], m = faces[t + 1];
    const double twice = cross2(uv[2 * m] - uv[2 * a], uv[2 * m + 1] - uv[2 * a + 1], uv[2 * c] - uv[2 * a],
                                uv[2 * c + 1] - uv[2 * a + 1]);
    if (!(twice > 0)) return "face " + std::to_string(t / 3) + " is flipped or degenerate";
    area += twice / 2;
    for (int k = 0; k < 3; ++k)
      if (++directed[{faces[t + k], faces[t + (k + 1) % 3]}] > 1)
        return "edge " + std::to_string(faces[t + k]) + "-" + std::to_string(faces[t + (k + 1) % 3]) +
               " is used twice in one direction";
  }
  for (const auto& [e, count] : directed) {
    const bool on_polygon = e.first < b && e.second < b && (e.first + 1) % b == e.second;
    const bool reverse_polygon = e.first < b && e.second < b && (e.second + 1) % b == e.first;
    const bool twin = directed.count({e.second, e.first}) > 0;
    if (reverse_polygon) return "boundary edge " + std::to_string(e.second) + "-" + std::to_string(e.first) + " is reversed";
    if (!on_polygon && !twin) return "edge " + std::to_string(e.first) + "-" + std::to_string(e.second) + " is a hole's side";
  }
  for (int64_t i = 0; i < b; ++i)
    if (!directed.count({static_cast<int32_t>(i), static_cast<int32_t>((i + 1) % b)}))
      return "boundary edge " + std::to_string(i) + "-" + std::to_string((i + 1) % b) + " is missing";
  const double expected = polygon_area(first_points(uv, b));
  if (std::abs(area - expected) > 1e-9 * std::max(1.0, expected))
    return "faces cover " + std::to_string(area) + " of the chart's area " + std::to_string(expected);
  return "";
}

ChartRemeshResult remesh_chart(const ChartDomain& domain, const ChartRemeshOptions& options) {
  const double L = options.target_edge;
  GEOGRAD_CHECK(L > 0 && std::isfinite(L), "remesh_chart: target edge length ", L, " must be positive");
  const int64_t b = static_cast<int64_t>(domain.boundary_uv.size() / 2);
  GEOGRAD_CHECK(b >= 3 && domain.boundary_xyz.size() == 3 * static_cast<size_t>(b),
                "remesh_chart: the boundary has ", b, " samples; a chart needs 3");
  const size_t m = domain.uv.size() / 2;
  GEOGRAD_CHECK(domain.edge_scale.empty() || domain.edge_scale.size() == m, "remesh_chart: ", domain.edge_scale.size(),
                " edge scales for ", m, " vertices");
  for (double e : domain.edge_scale)
    GEOGRAD_CHECK(e > 0 && std::isfinite(e), "remesh_chart: edge scale ", e, " is not positive");
  GEOGRAD_CHECK(domain.direction.empty() || (domain.direction.size() == 3 * m && domain.anisotropy.size() == m),
                "remesh_chart: ", domain.direction.size() / 3, " directions and ", domain.anisotropy.size(),
                " anisotropies for ", m, " vertices");
  ChartDomain d = domain;  // in target edge lengths from here on
  for (auto* v : {&d.uv, &d.xyz, &d.boundary_uv, &d.boundary_xyz})
    for (double& x : *v) x /= L;
  const double area = polygon_area(d.boundary_uv);
  GEOGRAD_CHECK(area > 0, "remesh_chart: the boundary is not counter-clockwise in UV (signed area ", area * L * L, ")");
  const ChartMesh chart(d);

  // Points: the boundary (frozen), then the interior samples; weights 0.1 +- 0.05.
  std::vector<double> interior = seed_interior(d.boundary_uv, chart, options.seed);
  const int64_t n = b + static_cast<int64_t>(interior.size() / 2);
  std::vector<double> p0 = d.boundary_uv;
  p0.insert(p0.end(), interior.begin(), interior.end());
  Rng rng(options.seed ^ 0x5eedu);
  std::vector<double> w0(static_cast<size_t>(n));
  for (double& w : w0) w = 0.1 + 0.05 * rng.uniform(-1, 1);

  Tensor boundary = Tensor::from_vector(d.boundary_uv, Shape{b, 2});
  Tensor moving = Tensor::from_vector(interior, Shape{n - b, 2});
  Tensor weights = Tensor::from_vector(w0, Shape{n});
  moving.set_requires_grad(), weights.set_requires_grad();
  optim::AdamOptions adam_options;
  adam_options.lr = kLearningRate;
  optim::Adam adam({moving, weights}, adam_options);
  ChartRemeshResult result;
  Frame frame;
  for (int step = 0; step < std::max(options.steps, 0) + 1; ++step) {
    const Tensor points = n > b ? concat({boundary, moving}, 0) : boundary;
    if (step % std::max(options.refresh, 1) == 0) frame = make_frame(values(points), values(weights), b, chart, d.boundary_uv);
    if (step == options.steps) break;
    adam.zero_grad();
    const Tensor loss = chart_loss(points, weights, frame, chart, b);
    if (step == 0) result.initial_loss = loss.item();
    result.final_loss = loss.item();
    loss.backward();
    adam.step();
  }

  // Extraction: the soft triangles inside the chart, else the exact regular triangulation.
  const std::vector<double> p = values(n > b ? concat({boundary, moving}, 0) : boundary);
  std::vector<double> w = values(weights);
  for (double& x : w) x = std::min(std::abs(x), kMaxWeight);
  std::vector<int32_t> faces;
  {
    NoGradGuard no_grad;
    const Tensor pt = Tensor::from_vector(p, Shape{n, 2}), wt = Tensor::from_vector(w, Shape{n});
    const InclusionCandidates c = inclusion_candidates(pt, wt, chart_inclusion_options());
    faces = inside_faces(soft_triangles(pt, inclusion_score(pt, wt, c, chart_inclusion_options()), c).triangles, p,
                         d.boundary_uv);
  }
  if (!check_tiling(p, b, faces).empty()) {
    result.exact_fallback = true;
    faces = inside_faces(regular_triangulation(p, w).triangles, p, d.boundary_uv);
  }
  if (!check_tiling(p, b, faces).empty()) {
    result.constrained_fallback = true;
    faces = constrained_delaunay(p, b);
    const std::string problem = check_tiling(p, b, faces);
    GEOGRAD_CHECK(problem.empty(), "remesh_chart: no triangulation tiles the chart (", problem, ")");
  }
  result.faces = faces;
  NoGradGuard no_grad;
  const Tensor pt = Tensor::from_vector(p, Shape{n, 2});
  const std::vector<double> lifted = values(chart.lift_points(pt, chart.faces_of(pt)));
  result.uv.resize(2 * n);
  result.xyz.resize(3 * n);
  for (int64_t i = 0; i < n; ++i) {
    result.uv[2 * i] = p[2 * i] * L, result.uv[2 * i + 1] = p[2 * i + 1] * L;
    for (int k = 0; k < 3; ++k) result.xyz[3 * i + k] = i < b ? domain.boundary_xyz[3 * i + k] : lifted[3 * i + k] * L;
  }
  return result;
}

}  // namespace geograd::recon
