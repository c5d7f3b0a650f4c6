// Charts: segmentation, disc check, LSCM, validity and splitting (see charts.h).
#include "geograd/recon/charts.h"

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <numeric>
#include <sstream>
#include <unordered_map>

#include "geograd/core/error.h"
#include "geograd/recon/lscm.h"
#include "geograd/recon/polygon.h"
#include "geograd/recon/shape_approximation.h"

namespace geograd::recon {
namespace {

using Vec3 = Eigen::Vector3d;
using Vec2 = Eigen::Vector2d;

Vec3 point(const std::vector<double>& v, int64_t i) { return {v[3 * i], v[3 * i + 1], v[3 * i + 2]}; }
Vec2 uv_of(const std::vector<double>& uv, int64_t i) { return {uv[2 * i], uv[2 * i + 1]}; }

double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// Per-triangle singular values of the map from the 3-D triangle (in its own plane)
// to its UV triangle; s2 <= 0 when the UV triangle is flipped or degenerate.
struct Stretch {
  double s1 = 0, s2 = 0, area3 = 0;
};

Stretch stretch(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec2& q0, const Vec2& q1, const Vec2& q2) {
  const Vec3 e1 = p1 - p0, e2 = p2 - p0;
  const double l1 = e1.norm();
  Stretch s;
  s.area3 = 0.5 * e1.cross(e2).norm();
  if (l1 <= 0 || s.area3 <= 0) return s;
  const Vec3 x = e1 / l1, y = (e2 - e2.dot(x) * x).normalized();
  Eigen::Matrix2d P, Q;  // columns: the edges in the triangle's frame, in UV
  P << l1, e2.dot(x), 0, e2.dot(y);
  Q.col(0) = q1 - q0;
  Q.col(1) = q2 - q0;
  const Eigen::Matrix2d J = Q * P.inverse();
  // Singular values of a 2x2 matrix in closed form, signed by det J.
  const double a = 0.5 * (J(0, 0) + J(1, 1)), b = 0.5 * (J(0, 0) - J(1, 1)), c = 0.5 * (J(1, 0) - J(0, 1)),
               d = 0.5 * (J(1, 0) + J(0, 1));
  const double conformal = std::hypot(a, c), anti = std::hypot(b, d);
  s.s1 = conformal + anti;
  s.s2 = conformal - anti;
  return s;
}

// The faces as a local mesh: its own vertices, triangles and their half-edges.
struct Piece {
  std::vector<int32_t> faces, vertices, triangles;
  std::vector<double> positions;  // vertices x 3
};

Piece make_piece(const io::TriangleSoup& mesh, std::vector<int32_t> faces) {
  Piece p;
  std::sort(faces.begin(), faces.end());
  p.faces = std::move(faces);
  for (int32_t f : p.faces)
    for (int k = 0; k < 3; ++k) p.vertices.push_back(mesh.faces[3 * f + k]);
  std::sort(p.vertices.begin(), p.vertices.end());
  p.vertices.erase(std::unique(p.vertices.begin(), p.vertices.end()), p.vertices.end());
  for (int32_t f : p.faces)
    for (int k = 0; k < 3; ++k)
      p.triangles.push_back(static_cast<int32_t>(
          std::lower_bound(p.vertices.begin(), p.vertices.end(), mesh.faces[3 * f + k]) - p.vertices.begin()));
  for (int32_t v : p.vertices)
    for (int k = 0; k < 3; ++k) p.positions.push_back(mesh.vertices[3 * v + k]);
  return p;
}

// The boundary loop of a disc, or why the piece is not one.
struct DiscCheck {
  std::vector<int32_t> boundary;
  std::string problem;
};

DiscCheck check_disc(const Piece& p) {
  const int64_t V = static_cast<int64_t>(p.vertices.size()), F = static_cast<int64_t>(p.faces.size());
  std::unordered_map<int64_t, int32_t> directed;  // a * V + b -> count
  for (int64_t f = 0; f < F; ++f)
    for (int k = 0; k < 3; ++k) ++directed[p.triangles[3 * f + k] * V + p.triangles[3 * f + (k + 1) % 3]];
  DiscCheck out;
  std::vector<int32_t> next(V, -1);
  int64_t boundary_edges = 0;
  for (const auto& [key, count] : directed) {
    const int32_t a = static_cast<int32_t>(key / V), b = static_cast<int32_t>(key % V);
    if (count > 1) return {{}, "an edge is used twice in one direction"};
    if (directed.count(static_cast<int64_t>(b) * V + a)) continue;
    if (next[a] != -1) return {{}, "a boundary vertex is touched twice by the boundary"};
    next[a] = b;
    ++boundary_edges;
  }
  const int64_t E = (static_cast<int64_t>(directed.size()) + boundary_edges) / 2;
  int64_t loops = 0;
  std::vector<char> seen(V, 0);
  for (int32_t start = 0; start < V; ++start) {
    if (next[start] == -1 || seen[start]) continue;
    ++loops;
    for (int32_t v = start; !seen[v]; v = next[v]) {
      seen[v] = 1;
      if (loops == 1) out.boundary.push_back(v);
    }
  }
  const int64_t euler = V - E + F;
  if (loops != 1 || euler != 1)
    out.problem = "not a disc: " + std::to_string(loops) + " boundary loops, V - E + F = " + std::to_string(euler);
  return out;
}

// Two boundary vertices far apart: the one farthest from the first, then the one
// farthest from it.
std::pair<int32_t, int32_t> far_pins(const Piece& p, const std::vector<int32_t>& boundary) {
  auto farthest = [&](int32_t from) {
    int32_t best = boundary[0];
    double dist = -1;
    for (int32_t v : boundary) {
      const double d = (point(p.positions, v) - point(p.positions, from)).squaredNorm();
      if (d > dist) dist = d, best = v;
    }
    return best;
  };
  const int32_t a = farthest(boundary[0]);
  return {a, farthest(a)};
}

bool boundary_self_intersects(const std::vector<double>& uv, const std::vector<int32_t>& loop) {
  std::vector<double> polygon;
  for (int32_t v : loop) polygon.insert(polygon.end(), {uv[2 * v], uv[2 * v + 1]});
  return loop.size() >= 3 && polygon_crosses_itself(polygon);
}

std::string fixed(double x) {
  std::ostringstream s;
  s.precision(3);
  s << x;
  return s.str();
}

class ChartMaker {
 public:
  ChartMaker(const io::TriangleSoup& mesh, const ChartOptions& options, Charts& out)
      : mesh_(mesh), options_(options), out_(out) {}

  // Parameterises one connected face set, splitting it when it fails.
  void make(std::vector<int32_t> faces, int32_t depth) {
    Piece piece = make_piece(mesh_, std::move(faces));
    const std::string problem = try_chart(piece);
    if (problem.empty()) return;
    if (depth >= options_.max_split_depth || piece.faces.size() < 2) {
      out_.failed.push_back({piece.faces, problem});
      return;
    }
    for (std::vector<int32_t>& half : split(piece.faces))
      for (std::vector<int32_t>& part : connected_parts(std::move(half))) make(std::move(part), depth + 1);
  }

  // Merges neighbouring charts while the union is still a valid chart, smallest
  // chart first, each with the neighbour it shares the most edges with first; each
  // pair is tried once. Then renumbers the charts densely.
  void merge() {
    std::unordered_map<int64_t, std::vector<int32_t>> edge_faces;
    const int64_t V = mesh_.num_vertices();
    auto edge = [&](int32_t f, int k) {
      const int64_t a = mesh_.faces[3 * f + k], b = mesh_.faces[3 * f + (k + 1) % 3];
      return std::min(a, b) * V + std::max(a, b);
    };
    for (int32_t f = 0; f < static_cast<int32_t>(out_.face_chart.size()); ++f)
      if (out_.face_chart[f] >= 0)
        for (int k = 0; k < 3; ++k) edge_faces[edge(f, k)].push_back(f);
    std::vector<char> alive(out_.charts.size(), 1);
    std::set<std::pair<int32_t, int32_t>> tried;
    for (bool merged = true; merged;) {
      merged = false;
      std::vector<int32_t> order;
      for (int32_t c = 0; c < static_cast<int32_t>(alive.size()); ++c)
        if (alive[c]) order.push_back(c);
      std::stable_sort(order.begin(), order.end(),
                       [&](int32_t a, int32_t b) { return out_.charts[a].faces.size() < out_.charts[b].faces.size(); });
      for (size_t i = 0; i < order.size() && !merged; ++i) {
        const int32_t a = order[i];
        std::map<int32_t, int64_t> shared;
        for (int32_t f : out_.charts[a].faces)
          for (int k = 0; k < 3; ++k) {
            const std::vector<int32_t>& across = edge_faces[edge(f, k)];
            if (across.size() == 2)
              for (int32_t g : across)
                if (out_.face_chart[g] != a) ++shared[out_.face_chart[g]];
          }
        std::vector<std::pair<int64_t, int32_t>> by_shared;
        for (const auto& [b, n] : shared) by_shared.emplace_back(-n, b);
        std::sort(by_shared.begin(), by_shared.end());
        for (const auto& [n, b] : by_shared) {
          if (!tried.insert(std::minmax(a, b)).second) continue;
          std::vector<int32_t> faces = out_.charts[a].faces;
          faces.insert(faces.end(), out_.charts[b].faces.begin(), out_.charts[b].faces.end());
          if (!try_chart(make_piece(mesh_, std::move(faces))).empty()) continue;
          alive[a] = alive[b] = 0;
          alive.push_back(1);
          merged = true;
          break;
        }
      }
    }
    std::vector<Chart> kept;
    for (size_t c = 0; c < alive.size(); ++c)
      if (alive[c]) kept.push_back(std::move(out_.charts[c]));
    out_.charts = std::move(kept);
    for (size_t c = 0; c < out_.charts.size(); ++c)
      for (int32_t f : out_.charts[c].faces) out_.face_chart[f] = static_cast<int32_t>(c);
  }

  // The connected pieces (across edges with exactly two faces in the set) of a face set.
  std::vector<std::vector<int32_t>> connected_parts(std::vector<int32_t> faces) const {
    std::unordered_map<int64_t, std::vector<int32_t>> by_edge;  // undirected edge -> slots
    const int64_t V = mesh_.num_vertices();
    for (size_t s = 0; s < faces.size(); ++s)
      for (int k = 0; k < 3; ++k) {
        const int64_t a = mesh_.faces[3 * faces[s] + k], b = mesh_.faces[3 * faces[s] + (k + 1) % 3];
        by_edge[std::min(a, b) * V + std::max(a, b)].push_back(static_cast<int32_t>(s));
      }
    std::vector<int32_t> root(faces.size());
    std::iota(root.begin(), root.end(), 0);
    auto find = [&](int32_t x) {
      while (root[x] != x) x = root[x] = root[root[x]];
      return x;
    };
    for (const auto& [edge, slots] : by_edge)
      if (slots.size() == 2) root[find(slots[0])] = find(slots[1]);
    std::vector<std::vector<int32_t>> parts;
    std::unordered_map<int32_t, size_t> part_of;
    for (size_t s = 0; s < faces.size(); ++s) {
      const auto [it, fresh] = part_of.emplace(find(static_cast<int32_t>(s)), parts.size());
      if (fresh) parts.emplace_back();
      parts[it->second].push_back(faces[s]);
    }
    return parts;
  }

 private:
  // "" when the piece became a chart, else why not.
  std::string try_chart(const Piece& p) {
    if (static_cast<int64_t>(p.vertices.size()) > options_.max_chart_vertices)
      return "more than " + std::to_string(options_.max_chart_vertices) + " vertices";
    DiscCheck disc = check_disc(p);
    if (!disc.problem.empty()) return disc.problem;
    const auto [pin_a, pin_b] = far_pins(p, disc.boundary);
    LscmResult map = lscm(p.positions, p.triangles, pin_a, pin_b);
    if (!map.error.empty()) return map.error;
    std::vector<double>& uv = map.uv;
    double area3 = 0, area_uv = 0;
    for (size_t t = 0; t < p.faces.size(); ++t) {
      const int32_t* c = &p.triangles[3 * t];
      area3 += 0.5 * (point(p.positions, c[1]) - point(p.positions, c[0]))
                         .cross(point(p.positions, c[2]) - point(p.positions, c[0]))
                         .norm();
      area_uv += 0.5 * cross2(uv_of(uv, c[1]) - uv_of(uv, c[0]), uv_of(uv, c[2]) - uv_of(uv, c[0]));
    }
    if (!(std::abs(area_uv) > 0)) return "LSCM collapsed the chart";
    // LSCM may return the mirror image: reflect it so the faces keep their winding.
    const double scale = std::sqrt(area3 / std::abs(area_uv));
    for (size_t v = 0; v < p.vertices.size(); ++v) {
      uv[2 * v] *= area_uv < 0 ? -scale : scale;
      uv[2 * v + 1] *= scale;
    }
    const ChartDistortion d = chart_distortion(p.positions, p.triangles, uv);
    if (!std::isfinite(d.max_angle)) return "flipped or degenerate UV triangles";
    if (boundary_self_intersects(uv, disc.boundary)) return "the UV boundary overlaps itself";
    if (d.max_angle > options_.max_angle_distortion)
      return "angle distortion " + fixed(d.max_angle) + " above " + fixed(options_.max_angle_distortion);
    if (d.max_area > options_.max_area_distortion)
      return "area distortion " + fixed(d.max_area) + " above " + fixed(options_.max_area_distortion);
    const int32_t id = static_cast<int32_t>(out_.charts.size());
    for (int32_t f : p.faces) out_.face_chart[f] = id;
    out_.charts.push_back({p.faces, p.vertices, p.triangles, std::move(uv), std::move(disc.boundary), area3, d});
    return "";
  }

  // Two halves by the plane through the area-weighted median centroid, normal to
  // the centroids' principal axis; each half has at least one face.
  std::vector<std::vector<int32_t>> split(const std::vector<int32_t>& faces) const {
    std::vector<Vec3> centroid;
    std::vector<double> area;
    Vec3 mean = Vec3::Zero();
    double total = 0;
    for (int32_t f : faces) {
      const Vec3 a = point(mesh_.vertices, mesh_.faces[3 * f]), b = point(mesh_.vertices, mesh_.faces[3 * f + 1]),
                 c = point(mesh_.vertices, mesh_.faces[3 * f + 2]);
      centroid.push_back((a + b + c) / 3);
      area.push_back(std::max(0.5 * (b - a).cross(c - a).norm(), 1e-300));
      mean += area.back() * centroid.back();
      total += area.back();
    }
    mean /= total;
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (size_t s = 0; s < faces.size(); ++s) cov += area[s] * (centroid[s] - mean) * (centroid[s] - mean).transpose();
    const Vec3 axis = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvectors().col(2);
    std::vector<size_t> order(faces.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t b) { return centroid[a].dot(axis) < centroid[b].dot(axis); });
    std::vector<std::vector<int32_t>> halves(2);
    double below = 0;
    for (size_t k = 0; k < order.size(); ++k) {
      const bool first = k == 0 || (k + 1 < order.size() && below + 0.5 * area[order[k]] < 0.5 * total);
      below += area[order[k]];
      halves[first ? 0 : 1].push_back(faces[order[k]]);
    }
    return halves;
  }

  const io::TriangleSoup& mesh_;
  const ChartOptions& options_;
  Charts& out_;
};

}  // namespace

ChartDistortion chart_distortion(const std::vector<double>& vertices, const std::vector<int32_t>& triangles,
                                 const std::vector<double>& uv) {
  ChartDistortion d;
  double weight = 0;
  for (size_t t = 0; t + 2 < triangles.size(); t += 3) {
    const int32_t* c = &triangles[t];
    const Stretch s = stretch(point(vertices, c[0]), point(vertices, c[1]), point(vertices, c[2]), uv_of(uv, c[0]),
                              uv_of(uv, c[1]), uv_of(uv, c[2]));
    const double angle = s.s2 > 0 ? s.s1 / s.s2 - 1 : std::numeric_limits<double>::infinity();
    const double area = s.s2 > 0 ? std::abs(std::log(s.s1 * s.s2)) : std::numeric_limits<double>::infinity();
    d.max_angle = std::max(d.max_angle, angle);
    d.max_area = std::max(d.max_area, area);
    d.mean_angle += s.area3 * angle;
    d.mean_area += s.area3 * area;
    weight += s.area3;
  }
  if (weight > 0) d.mean_angle /= weight, d.mean_area /= weight;
  return d;
}

ChartDistortion overall_distortion(const std::vector<Chart>& charts) {
  ChartDistortion d;
  double area = 0;
  for (const Chart& c : charts) {
    d.max_angle = std::max(d.max_angle, c.distortion.max_angle);
    d.max_area = std::max(d.max_area, c.distortion.max_area);
    d.mean_angle += c.area * c.distortion.mean_angle;
    d.mean_area += c.area * c.distortion.mean_area;
    area += c.area;
  }
  if (area > 0) d.mean_angle /= area, d.mean_area /= area;
  return d;
}

Charts make_charts(const io::TriangleSoup& mesh, const ChartOptions& options) {
  GEOGRAD_CHECK(options.target_charts >= 1 && options.max_chart_vertices >= 3 && options.max_split_depth >= 0 &&
                    options.vsa_iterations >= 0 && options.max_angle_distortion > 0 &&
                    options.max_area_distortion > 0,
                "make_charts: options out of range (target_charts >= 1, max_chart_vertices >= 3, "
                "max_split_depth >= 0, vsa_iterations >= 0, distortion bounds > 0)");
  const int64_t F = mesh.num_faces(), V = mesh.num_vertices();
  Charts out;
  out.face_chart.assign(F, -1);
  if (F == 0) return out;

  // Degenerate faces stay out of the segmentation.
  std::vector<double> area(F);
  double mean_area = 0;
  for (int64_t f = 0; f < F; ++f) {
    const int32_t* c = &mesh.faces[3 * f];
    area[f] = 0.5 * (point(mesh.vertices, c[1]) - point(mesh.vertices, c[0]))
                        .cross(point(mesh.vertices, c[2]) - point(mesh.vertices, c[0]))
                        .norm();
    mean_area += area[f] / F;
  }
  std::vector<int32_t> kept, degenerate;
  for (int64_t f = 0; f < F; ++f) {
    const int32_t* c = &mesh.faces[3 * f];
    const bool bad = c[0] == c[1] || c[1] == c[2] || c[0] == c[2] || !(area[f] > 1e-12 * mean_area);
    (bad ? degenerate : kept).push_back(static_cast<int32_t>(f));
  }
  if (!degenerate.empty()) out.failed.push_back({degenerate, "degenerate faces (a repeated vertex or zero area)"});
  if (kept.empty()) return out;

  std::vector<int32_t> kept_faces;
  for (int32_t f : kept) kept_faces.insert(kept_faces.end(), &mesh.faces[3 * f], &mesh.faces[3 * f] + 3);
  const int64_t by_size = (V + options.max_chart_vertices - 1) / options.max_chart_vertices;
  const PlanarRegions regions = approximate_planar_regions(
      mesh.vertices, kept_faces, static_cast<int32_t>(std::max<int64_t>(options.target_charts, by_size)),
      options.vsa_iterations);
  std::vector<std::vector<int32_t>> by_region(regions.regions);
  std::vector<int32_t> refused;
  for (size_t k = 0; k < kept.size(); ++k)
    (regions.face_region[k] < 0 ? refused : by_region[regions.face_region[k]]).push_back(kept[k]);
  if (!refused.empty())
    out.failed.push_back({refused, "non-manifold: a third face on an edge, a non-manifold vertex, or an orientation "
                                   "opposite to a neighbour's"});
  ChartMaker maker(mesh, options, out);
  for (std::vector<int32_t>& region : by_region)
    for (std::vector<int32_t>& part : maker.connected_parts(std::move(region))) maker.make(std::move(part), 0);
  maker.merge();
  return out;
}

}  // namespace geograd::recon
