// Collapses, flips and tangential relaxation of a remeshed surface (see recon/mesh_relax.h).
#include "geograd/recon/mesh_relax.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <unordered_map>

#include "cgal/cgal_recon.h"
#include "geograd/core/error.h"

namespace geograd::recon {
namespace {

using Vec = std::array<double, 3>;

Vec add(const Vec& a, const Vec& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
Vec sub(const Vec& a, const Vec& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec scaled(const Vec& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
Vec cross(const Vec& a, const Vec& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(const Vec& a, const Vec& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double norm(const Vec& a) { return std::sqrt(dot(a, a)); }

// An undirected edge as one number, and its two ends (the smaller first).
uint64_t edge_key(int32_t a, int32_t b) {
  if (a > b) std::swap(a, b);
  return (static_cast<uint64_t>(static_cast<uint32_t>(a)) << 32) | static_cast<uint32_t>(b);
}
int32_t first_end(uint64_t key) { return static_cast<int32_t>(key >> 32); }
int32_t second_end(uint64_t key) { return static_cast<int32_t>(key & 0xffffffffu); }

constexpr double kDegree = 3.14159265358979323846 / 180;

// What a change is judged by, over the faces it changes: how many corner angles
// lie outside [30, 90] degrees (the share mesh_quality reports) and the smallest.
struct Shape {
  int bad = 0;
  double min = INFINITY;  // radians
};

struct Mesh {
  std::vector<double>& x;
  std::vector<int32_t>& f;

  Vec at(int32_t v) const { return {x[3 * v], x[3 * v + 1], x[3 * v + 2]}; }
  // Twice the area times the unit normal of the triangle (a, b, c).
  Vec area_normal(int32_t a, int32_t b, int32_t c) const { return cross(sub(at(b), at(a)), sub(at(c), at(a))); }
  // Adds the triangle (a, b, c) to a shape summary.
  void add_shape(int32_t a, int32_t b, int32_t c, Shape& s) const {
    const int32_t v[3] = {a, b, c};
    for (int k = 0; k < 3; ++k) {
      const Vec u = sub(at(v[(k + 1) % 3]), at(v[k])), w = sub(at(v[(k + 2) % 3]), at(v[k]));
      const double angle = std::atan2(norm(cross(u, w)), dot(u, w));
      s.bad += angle < 30 * kDegree - 1e-12 || angle > 90 * kDegree + 1e-12;
      s.min = std::min(s.min, angle);
    }
  }
};

// A change helps when it leaves fewer bad angles without a new sliver (the smallest
// angle falls below neither its old value nor 20 degrees), or as many with a larger
// smallest angle.
bool helps(const Shape& after, const Shape& before) {
  if (after.bad < before.bad) return after.min >= std::min(before.min, 20 * kDegree);
  return after.bad == before.bad && after.min > before.min + 1e-9;
}

// A collapse, which also serves the vertex budget, needs only to make nothing worse.
bool no_worse(const Shape& after, const Shape& before) {
  return after.bad <= before.bad && after.min >= std::min(before.min, 20 * kDegree);
}

// The angle between two area normals (pi when either is degenerate).
double turn(const Vec& n1, const Vec& n2) {
  const double l = norm(n1) * norm(n2);
  return l > 0 ? std::acos(std::clamp(dot(n1, n2) / l, -1.0, 1.0)) : 3.14159265358979323846;
}

// The faces on each side of every edge: the second -1 on the boundary, both -1 on
// an edge of more than two faces (which, like a boundary edge, nothing changes).
std::unordered_map<uint64_t, std::array<int32_t, 2>> edge_faces(const std::vector<int32_t>& faces) {
  std::unordered_map<uint64_t, std::array<int32_t, 2>> out;
  std::unordered_map<uint64_t, int> count;
  for (size_t t = 0; t < faces.size() / 3; ++t)
    for (int k = 0; k < 3; ++k) {
      const uint64_t key = edge_key(faces[3 * t + k], faces[3 * t + (k + 1) % 3]);
      std::array<int32_t, 2>& sides =
          out.try_emplace(key, std::array<int32_t, 2>{static_cast<int32_t>(t), -1}).first->second;
      const int n = ++count[key];
      if (n == 2) sides[1] = static_cast<int32_t>(t);
      if (n > 2) sides = {-1, -1};
    }
  return out;
}

// The corner of face t that is neither a nor b.
int32_t third(const std::vector<int32_t>& faces, int32_t t, int32_t a, int32_t b) {
  for (int k = 0; k < 3; ++k)
    if (faces[3 * t + k] != a && faces[3 * t + k] != b) return faces[3 * t + k];
  return -1;
}

// Passes of flips until none helps (at most 10). Returns the flips made.
int64_t flip_edges(Mesh& m, double flat) {
  auto edges = edge_faces(m.f);
  std::vector<int32_t> valence(m.x.size() / 3, 0);
  for (const auto& [k, t] : edges) ++valence[first_end(k)], ++valence[second_end(k)];
  int64_t flips = 0;
  for (int pass = 0; pass < 10; ++pass) {
    int64_t flipped = 0;
    std::vector<uint64_t> keys;
    for (const auto& [k, t] : edges) keys.push_back(k);
    std::sort(keys.begin(), keys.end());  // a fixed order: the result is deterministic
    for (uint64_t k : keys) {
      const auto found = edges.find(k);
      if (found == edges.end() || found->second[1] < 0) continue;
      const auto [t1, t2] = found->second;
      int32_t a = first_end(k), b = second_end(k);
      if (valence[a] <= 3 || valence[b] <= 3) continue;
      // Orient a -> b as in t1 = (a, b, c); then t2 = (b, a, d).
      for (int j = 0; j < 3; ++j)
        if (m.f[3 * t1 + j] == b && m.f[3 * t1 + (j + 1) % 3] == a) std::swap(a, b);
      const int32_t c = third(m.f, t1, a, b), d = third(m.f, t2, a, b);
      if (c == d || edges.count(edge_key(c, d))) continue;
      const Vec n1 = m.area_normal(a, b, c), n2 = m.area_normal(b, a, d);
      const Vec n3 = m.area_normal(a, d, c), n4 = m.area_normal(d, b, c);
      if (turn(n1, n2) > flat || turn(n3, n4) > flat || dot(n3, add(n1, n2)) <= 0 ||
          dot(n4, add(n1, n2)) <= 0)
        continue;
      Shape before, after;
      m.add_shape(a, b, c, before), m.add_shape(b, a, d, before);
      m.add_shape(a, d, c, after), m.add_shape(d, b, c, after);
      if (!helps(after, before)) continue;
      const std::array<int32_t, 3> f1{a, d, c}, f2{d, b, c};
      std::copy(f1.begin(), f1.end(), m.f.begin() + 3 * t1);
      std::copy(f2.begin(), f2.end(), m.f.begin() + 3 * t2);
      edges.erase(found);
      edges[edge_key(c, d)] = {t1, t2};
      for (auto& s : edges[edge_key(b, c)]) s = s == t1 ? t2 : s;
      for (auto& s : edges[edge_key(a, d)]) s = s == t2 ? t1 : s;
      --valence[a], --valence[b], ++valence[c], ++valence[d];
      ++flipped;
    }
    flips += flipped;
    if (flipped == 0) break;
  }
  return flips;
}

// The vertices on no boundary edge and no feature edge.
std::vector<char> movable_vertices(const Mesh& m, double feature) {
  std::vector<char> movable(m.x.size() / 3, 1);
  for (const auto& [k, t] : edge_faces(m.f)) {
    const int32_t a = first_end(k), b = second_end(k);
    const bool fixed = t[1] < 0 || turn(m.area_normal(m.f[3 * t[0]], m.f[3 * t[0] + 1], m.f[3 * t[0] + 2]),
                                        m.area_normal(m.f[3 * t[1]], m.f[3 * t[1] + 1], m.f[3 * t[1] + 2])) > feature;
    if (fixed) movable[a] = movable[b] = 0;
  }
  return movable;
}

// The faces around each vertex.
std::vector<std::vector<int32_t>> vertex_faces(const std::vector<int32_t>& faces, int64_t V) {
  std::vector<std::vector<int32_t>> star(static_cast<size_t>(V));
  for (size_t t = 0; t < faces.size() / 3; ++t)
    for (int k = 0; k < 3; ++k) star[faces[3 * t + k]].push_back(static_cast<int32_t>(t));
  return star;
}

// Edges shorter than `shortest`, shortest first, collapsed onto their midpoint
// (projected onto the surface; onto the end that may not move when one may not),
// where the two ends share exactly the two neighbours opposite the edge (so the
// mesh stays manifold), those keep at least three faces, no new edge is longer
// than `longest`, no face turns by more than 30 degrees, and the changed faces'
// shape is `no_worse`. A collapse's neighbourhood is not touched again in the same
// call (its faces lists are out of date). At most `most` collapses; returns how many.
int64_t collapse_short_edges(Mesh& m, double feature, double shortest, double longest, int64_t most,
                             const io::TriangleSoup& surface) {
  const int64_t V = static_cast<int64_t>(m.x.size() / 3);
  const std::vector<char> movable = movable_vertices(m, feature);
  const std::vector<std::vector<int32_t>> star = vertex_faces(m.f, V);
  std::vector<std::pair<double, uint64_t>> candidates;
  std::vector<double> midpoints;
  for (const auto& [k, t] : edge_faces(m.f)) {
    const int32_t a = first_end(k), b = second_end(k);
    const double length = norm(sub(m.at(a), m.at(b)));
    if (t[1] < 0 || length >= shortest || (!movable[a] && !movable[b])) continue;
    candidates.emplace_back(length, k);
  }
  std::sort(candidates.begin(), candidates.end());
  for (const auto& [length, k] : candidates) {
    const Vec mid = scaled(add(m.at(first_end(k)), m.at(second_end(k))), 0.5);
    midpoints.insert(midpoints.end(), mid.begin(), mid.end());
  }
  if (candidates.empty()) return 0;
  const std::vector<double> projected = cgal::closest_faces(surface, midpoints).point;

  std::vector<char> dead(m.f.size() / 3, 0), touched(static_cast<size_t>(V), 0);
  int64_t collapses = 0;
  for (size_t i = 0; i < candidates.size() && collapses < most; ++i) {
    int32_t a = first_end(candidates[i].second), b = second_end(candidates[i].second);
    if (touched[a] || touched[b]) continue;
    if (!movable[a]) std::swap(a, b);  // a goes, b stays (and moves when it may)
    const Vec target = !movable[b] ? m.at(b) : Vec{projected[3 * i], projected[3 * i + 1], projected[3 * i + 2]};
    std::vector<int32_t> around_a, around_b, between;
    for (int32_t t : star[a])
      for (int k = 0; k < 3; ++k) around_a.push_back(m.f[3 * t + k]);
    for (int32_t t : star[b])
      for (int k = 0; k < 3; ++k) around_b.push_back(m.f[3 * t + k]);
    for (auto* list : {&around_a, &around_b}) {
      std::sort(list->begin(), list->end());
      list->erase(std::unique(list->begin(), list->end()), list->end());
    }
    std::set_intersection(around_a.begin(), around_a.end(), around_b.begin(), around_b.end(),
                          std::back_inserter(between));
    if (between.size() != 4) continue;  // a, b and the two opposite corners
    bool ok = true;
    for (int32_t v : between)
      if (v != a && v != b) ok = ok && star[v].size() > 3;
    if (!ok) continue;
    Shape before, after;
    std::vector<Vec> normals;
    std::vector<int32_t> kept;  // the faces that stay, around a and b
    for (int32_t t : star[a]) m.add_shape(m.f[3 * t], m.f[3 * t + 1], m.f[3 * t + 2], before);
    for (int32_t t : star[b]) {
      bool has_a = false;
      for (int k = 0; k < 3; ++k) has_a = has_a || m.f[3 * t + k] == a;
      if (!has_a) m.add_shape(m.f[3 * t], m.f[3 * t + 1], m.f[3 * t + 2], before);
    }
    for (auto* list : {&star[a], &star[b]})
      for (int32_t t : *list) {
        bool has_a = false, has_b = false;
        for (int k = 0; k < 3; ++k) has_a = has_a || m.f[3 * t + k] == a, has_b = has_b || m.f[3 * t + k] == b;
        if (has_a && has_b) continue;
        kept.push_back(t);
        normals.push_back(m.area_normal(m.f[3 * t], m.f[3 * t + 1], m.f[3 * t + 2]));
      }
    const Vec old_b = m.at(b);
    std::vector<int32_t> old_faces;
    for (int32_t t : kept) old_faces.insert(old_faces.end(), m.f.begin() + 3 * t, m.f.begin() + 3 * t + 3);
    for (int32_t t : kept)
      for (int k = 0; k < 3; ++k)
        if (m.f[3 * t + k] == a) m.f[3 * t + k] = b;
    for (int k = 0; k < 3; ++k) m.x[3 * b + k] = target[k];
    for (size_t j = 0; j < kept.size() && ok; ++j) {
      const int32_t t = kept[j];
      m.add_shape(m.f[3 * t], m.f[3 * t + 1], m.f[3 * t + 2], after);
      ok = turn(m.area_normal(m.f[3 * t], m.f[3 * t + 1], m.f[3 * t + 2]), normals[j]) < 30 * kDegree;
      for (int k = 0; k < 3 && ok; ++k) ok = norm(sub(m.at(m.f[3 * t + k]), m.at(m.f[3 * t + (k + 1) % 3]))) <= longest;
    }
    ok = ok && no_worse(after, before);
    if (!ok) {
      for (size_t j = 0; j < kept.size(); ++j)
        std::copy(old_faces.begin() + 3 * j, old_faces.begin() + 3 * j + 3, m.f.begin() + 3 * kept[j]);
      for (int k = 0; k < 3; ++k) m.x[3 * b + k] = old_b[k];
      continue;
    }
    for (int32_t t : star[a])
      if (std::find(kept.begin(), kept.end(), t) == kept.end()) dead[t] = 1;
    for (const auto* list : {&around_a, &around_b})
      for (int32_t v : *list) touched[v] = 1;  // their stars are out of date
    ++collapses;
  }
  std::vector<int32_t> alive;
  for (size_t t = 0; t < dead.size(); ++t)
    if (!dead[t]) alive.insert(alive.end(), m.f.begin() + 3 * t, m.f.begin() + 3 * t + 3);
  m.f = std::move(alive);
  return collapses;
}

// One Jacobi round of tangential relaxation of the movable vertices, projected onto
// the surface; each move is then kept (in vertex order, against its neighbours'
// positions so far) only if it `helps` the vertex's faces and turns none of them by
// more than 30 degrees. Returns the moves kept.
int64_t relax_vertices(Mesh& m, double feature, const io::TriangleSoup& surface) {
  const int64_t V = static_cast<int64_t>(m.x.size() / 3);
  const std::vector<char> movable = movable_vertices(m, feature);
  const std::vector<std::vector<int32_t>> star = vertex_faces(m.f, V);
  auto normal_of = [&](int32_t t) { return m.area_normal(m.f[3 * t], m.f[3 * t + 1], m.f[3 * t + 2]); };
  auto star_shape = [&](int32_t v) {
    Shape s;
    for (int32_t t : star[v]) m.add_shape(m.f[3 * t], m.f[3 * t + 1], m.f[3 * t + 2], s);
    return s;
  };

  std::vector<int32_t> moving;
  std::vector<double> targets;
  for (int32_t v = 0; v < V; ++v) {
    if (!movable[v] || star[v].empty()) continue;
    Vec centroid{0, 0, 0}, normal{0, 0, 0};
    double area = 0;
    for (int32_t t : star[v]) {
      const Vec n = normal_of(t);
      const double w = norm(n);
      const Vec c = scaled(add(add(m.at(m.f[3 * t]), m.at(m.f[3 * t + 1])), m.at(m.f[3 * t + 2])), 1.0 / 3);
      centroid = add(centroid, scaled(c, w)), normal = add(normal, n), area += w;
    }
    if (!(area > 0) || !(norm(normal) > 0)) continue;
    normal = scaled(normal, 1 / norm(normal));
    Vec step = sub(scaled(centroid, 1 / area), m.at(v));
    step = sub(step, scaled(normal, dot(step, normal)));
    const Vec target = add(m.at(v), step);
    moving.push_back(v);
    targets.insert(targets.end(), target.begin(), target.end());
  }
  if (moving.empty()) return 0;
  const std::vector<double> projected = cgal::closest_faces(surface, targets).point;

  int64_t kept = 0;
  for (size_t i = 0; i < moving.size(); ++i) {
    const int32_t v = moving[i];
    const Vec old = m.at(v);
    const Shape before = star_shape(v);
    std::vector<Vec> normals;
    for (int32_t t : star[v]) normals.push_back(normal_of(t));
    for (int k = 0; k < 3; ++k) m.x[3 * v + k] = projected[3 * i + k];
    bool ok = helps(star_shape(v), before);
    for (size_t j = 0; j < star[v].size() && ok; ++j) ok = turn(normal_of(star[v][j]), normals[j]) < 30 * kDegree;
    if (ok) {
      ++kept;
    } else {
      for (int k = 0; k < 3; ++k) m.x[3 * v + k] = old[k];
    }
  }
  return kept;
}

}  // namespace

MeshRelaxStats relax_mesh(std::vector<double>& vertices, std::vector<int32_t>& faces, const io::TriangleSoup& surface,
                          const MeshRelaxOptions& options) {
  GEOGRAD_CHECK(vertices.size() % 3 == 0 && faces.size() % 3 == 0, "relax_mesh: ", vertices.size(),
                " vertex coordinates and ", faces.size(), " face corners are not triples");
  for (int32_t v : faces)
    GEOGRAD_CHECK(v >= 0 && static_cast<size_t>(v) < vertices.size() / 3, "relax_mesh: face vertex ", v,
                  " out of range (", vertices.size() / 3, " vertices)");
  Mesh m{vertices, faces};
  MeshRelaxStats stats;
  const double flat = options.flat_deg * kDegree, feature = options.feature_deg * kDegree;
  std::vector<char> used(vertices.size() / 3, 0);
  for (int32_t v : faces) used[v] = 1;
  const int64_t in_use = std::count(used.begin(), used.end(), 1);
  for (int round = 0; round < options.rounds; ++round) {
    if (options.target_edge > 0)
      stats.collapses += collapse_short_edges(m, feature, options.collapse_below * options.target_edge,
                                              options.collapse_longest * options.target_edge,
                                              in_use - stats.collapses - options.min_vertices, surface);
    if (options.keep_directions) continue;
    stats.flips += flip_edges(m, flat);
    stats.moves += relax_vertices(m, feature, surface);
  }
  if (!options.keep_directions) stats.flips += flip_edges(m, flat);
  return stats;
}

}  // namespace geograd::recon
