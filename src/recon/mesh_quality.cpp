// Triangle shape and topology of one mesh (see recon/mesh_quality.h).
#include "geograd/recon/mesh_quality.h"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <utility>

#include "cgal/cgal_recon.h"
#include "geograd/core/error.h"

namespace geograd::recon {

namespace {

constexpr double kPi = 3.14159265358979323846;

class UnionFind {
 public:
  explicit UnionFind(size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  int64_t root(int64_t i) {
    while (parent_[i] != i) i = parent_[i] = parent_[parent_[i]];
    return i;
  }
  void unite(int64_t a, int64_t b) { parent_[root(a)] = root(b); }

 private:
  std::vector<int64_t> parent_;
};

void check_mesh(const io::TriangleSoup& m) {
  const int64_t V = m.num_vertices();
  GEOGRAD_CHECK(m.vertices.size() % 3 == 0 && m.faces.size() % 3 == 0, m.source,
                ": vertices and faces must be V x 3 and F x 3");
  for (double x : m.vertices) GEOGRAD_CHECK(std::isfinite(x), m.source, ": a vertex coordinate is NaN or infinite");
  for (size_t i = 0; i < m.faces.size(); ++i)
    GEOGRAD_CHECK(m.faces[i] >= 0 && m.faces[i] < V, m.source, ": face ", i / 3, " has vertex index ", m.faces[i],
                  ", out of range (", V, " vertices)");
}

Eigen::Vector3d point(const io::TriangleSoup& m, int32_t v) {
  return Eigen::Vector3d(m.vertices[3 * v], m.vertices[3 * v + 1], m.vertices[3 * v + 2]);
}

bool repeated_corner(const int32_t* c) { return c[0] == c[1] || c[1] == c[2] || c[0] == c[2]; }

void measure_triangles(const io::TriangleSoup& m, MeshQuality& q) {
  int64_t angles = 0, good = 0, shaped = 0;
  double min_angle = std::numeric_limits<double>::infinity(), ratio_sum = 0;
  for (int64_t f = 0; f < m.num_faces(); ++f) {
    const int32_t* c = &m.faces[3 * f];
    const Eigen::Vector3d p[3] = {point(m, c[0]), point(m, c[1]), point(m, c[2])};
    const double twice_area = (p[1] - p[0]).cross(p[2] - p[0]).norm();
    // Coincident corners are tested apart: with fused multiply-adds the cross
    // product of two equal edges need not come out exactly 0.
    if (repeated_corner(c) || p[0] == p[1] || p[1] == p[2] || p[0] == p[2] || twice_area == 0) {
      ++q.degenerate_faces;
      continue;
    }
    double side[3];
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d u = p[(k + 1) % 3] - p[k], v = p[(k + 2) % 3] - p[k];
      // atan2 keeps its precision near 0 and 180 degrees, where acos loses it.
      const double deg = std::atan2(u.cross(v).norm(), u.dot(v)) * 180 / kPi;
      min_angle = std::min(min_angle, deg);
      good += deg >= 30 - 1e-9 && deg <= 90 + 1e-9;
      ++angles;
      side[k] = u.norm();
    }
    // 2r/R with r = A / s and R = abc / (4A): 8 A^2 / (s a b c).
    const double s = 0.5 * (side[0] + side[1] + side[2]);
    ratio_sum += 2 * twice_area * twice_area / (s * side[0] * side[1] * side[2]);
    ++shaped;
  }
  if (shaped == 0) return;
  q.min_angle_deg = min_angle;
  q.angles_30_90 = static_cast<double>(good) / static_cast<double>(angles);
  q.radius_ratio = ratio_sum / static_cast<double>(shaped);
}

// One side of a face: the undirected edge (lo << 32 | hi) and the face's corner it starts at.
struct Side {
  uint64_t key;
  int64_t corner;  // 3 f + k
  bool operator<(const Side& o) const { return key != o.key ? key < o.key : corner < o.corner; }
};

// The corner of face f at vertex v.
int64_t corner_at(const io::TriangleSoup& m, int64_t f, int32_t v) {
  for (int k = 0; k < 3; ++k)
    if (m.faces[3 * f + k] == v) return 3 * f + k;
  return -1;
}

void measure_topology(const io::TriangleSoup& m, MeshQuality& q) {
  const int64_t V = m.num_vertices(), F = m.num_faces();
  std::vector<Side> sides;
  sides.reserve(3 * static_cast<size_t>(F));
  UnionFind vertices(static_cast<size_t>(V));
  std::vector<char> used(static_cast<size_t>(V), 0);
  std::vector<int64_t> valid_faces;
  for (int64_t f = 0; f < F; ++f) {
    const int32_t* c = &m.faces[3 * f];
    if (repeated_corner(c)) continue;
    valid_faces.push_back(f);
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = static_cast<uint32_t>(c[k]), b = static_cast<uint32_t>(c[(k + 1) % 3]);
      sides.push_back({(static_cast<uint64_t>(std::min(a, b)) << 32) | std::max(a, b), 3 * f + k});
      used[a] = 1;
      vertices.unite(a, b);
    }
  }
  std::sort(sides.begin(), sides.end());

  // Corners around a vertex are one fan when linked through the edges two faces share.
  UnionFind corners(3 * static_cast<size_t>(F));
  UnionFind boundary(static_cast<size_t>(V));
  std::vector<char> on_boundary(static_cast<size_t>(V), 0);
  std::vector<int64_t> edge_root;  // the component of each edge
  for (size_t i = 0; i < sides.size();) {
    size_t j = i;
    while (j < sides.size() && sides[j].key == sides[i].key) ++j;
    const int32_t lo = static_cast<int32_t>(sides[i].key >> 32), hi = static_cast<int32_t>(sides[i].key & 0xffffffffu);
    edge_root.push_back(vertices.root(lo));
    if (j - i == 1) {
      ++q.boundary_edges;
      boundary.unite(lo, hi);
      on_boundary[lo] = on_boundary[hi] = 1;
    } else if (j - i == 2) {
      const int64_t f = sides[i].corner / 3, g = sides[i + 1].corner / 3;
      corners.unite(corner_at(m, f, lo), corner_at(m, g, lo));
      corners.unite(corner_at(m, f, hi), corner_at(m, g, hi));
    } else {
      ++q.non_manifold_edges;
    }
    i = j;
  }

  std::vector<std::pair<int32_t, int64_t>> fans;  // (vertex, fan root)
  for (int64_t f : valid_faces)
    for (int k = 0; k < 3; ++k) fans.emplace_back(m.faces[3 * f + k], corners.root(3 * f + k));
  std::sort(fans.begin(), fans.end());
  fans.erase(std::unique(fans.begin(), fans.end()), fans.end());
  for (size_t i = 1; i < fans.size(); ++i)
    q.non_manifold_vertices += fans[i].first == fans[i - 1].first && (i < 2 || fans[i - 2].first != fans[i].first);

  // Per component (by its root vertex): V - E + F and boundary loops.
  std::vector<int64_t> chi(static_cast<size_t>(V), 0), loops(static_cast<size_t>(V), 0);
  for (int64_t v = 0; v < V; ++v) {
    if (!used[v]) continue;
    const int64_t r = vertices.root(v);
    chi[r] += 1;
    if (r == v) ++q.components;
    if (on_boundary[v] && boundary.root(v) == v) {
      ++loops[r];
      ++q.boundary_loops;
    }
  }
  for (int64_t r : edge_root) chi[r] -= 1;
  for (int64_t f : valid_faces) chi[vertices.root(m.faces[3 * f])] += 1;

  q.has_genus = q.manifold();
  q.genus = 0;
  for (int64_t v = 0; v < V && q.has_genus; ++v) {
    if (!used[v] || vertices.root(v) != v) continue;
    const int64_t twice_genus = 2 - chi[v] - loops[v];
    if (twice_genus < 0 || twice_genus % 2 != 0) q.has_genus = false;
    q.genus += twice_genus / 2;
  }
  if (!q.has_genus) q.genus = 0;
}

}  // namespace

MeshQuality mesh_quality(const io::TriangleSoup& mesh) {
  check_mesh(mesh);
  MeshQuality q;
  q.vertices = mesh.num_vertices();
  q.faces = mesh.num_faces();
  measure_triangles(mesh, q);
  measure_topology(mesh, q);
  if (q.faces > q.degenerate_faces) q.self_intersections = cgal::self_intersections(mesh);
  return q;
}

double bbox_diagonal(const io::TriangleSoup& mesh) {
  if (mesh.vertices.empty()) return 0;
  Eigen::Vector3d lo = point(mesh, 0), hi = lo;
  for (int32_t v = 1; v < mesh.num_vertices(); ++v) {
    lo = lo.cwiseMin(point(mesh, v));
    hi = hi.cwiseMax(point(mesh, v));
  }
  return (hi - lo).norm();
}

}  // namespace geograd::recon
