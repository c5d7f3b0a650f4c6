// MeshCNN's augmentations: scale_verts, flip_edges, slide_verts (rules in
// geograd/mesh/augment.h).
#include "geograd/mesh/augment.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "geograd/core/error.h"
#include "geograd/mesh/edge_table.h"
#include "vertex_pair_map.h"

namespace geograd::mesh {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Unit normal (v2 - v1) x (v1 - v0) of face f in its own orientation, or zero.
std::array<double, 3> face_normal(const std::vector<double>& vs, const int32_t* c) {
  const double* p0 = &vs[3 * c[0]];
  const double* p1 = &vs[3 * c[1]];
  const double* p2 = &vs[3 * c[2]];
  const double a[3] = {p2[0] - p1[0], p2[1] - p1[1], p2[2] - p1[2]};
  const double b[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
  std::array<double, 3> n = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  if (len > 0) {
    for (double& x : n) x /= len;
  }
  return n;
}

// The corner of face c that is neither lo nor hi.
int32_t apex(const int32_t* c, int32_t lo, int32_t hi) {
  for (int i = 0; i < 3; ++i) {
    if (c[i] != lo && c[i] != hi) return c[i];
  }
  return -1;
}

void replace_corner(int32_t* c, int32_t from, int32_t to) {
  for (int i = 0; i < 3; ++i) {
    if (c[i] == from) {
      c[i] = to;
      return;
    }
  }
}

// Edge k: its (lo, hi) vertices and up to two faces, numbered as the edge table does.
struct EdgeFaces {
  int32_t lo, hi, face[2];
};

// flip_edges with the visiting order supplied by order(E).
template <class Order>
int64_t flip_in_order(const std::vector<double>& vs, std::vector<int32_t>& faces, double p, const Order& make_order) {
  const int64_t nf = static_cast<int64_t>(faces.size() / 3);
  detail::VertexPairMap ids(static_cast<int64_t>(vs.size() / 3), 3 * nf / 2 + 3);
  std::vector<EdgeFaces> info;
  for (int64_t f = 0; f < nf; ++f) {
    const int32_t* c = &faces[3 * f];
    for (int i = 0; i < 3; ++i) {
      const int32_t lo = std::min(c[i], c[(i + 1) % 3]), hi = std::max(c[i], c[(i + 1) % 3]);
      int32_t k = ids.find(lo, hi);
      if (k < 0) {
        k = static_cast<int32_t>(info.size());
        ids.insert(lo, hi, k);
        info.push_back({lo, hi, {-1, -1}});
      }
      EdgeFaces& e = info[k];
      GEOGRAD_CHECK(e.face[1] < 0, "flip_edges: the edge between vertices ", lo, " and ", hi,
                    " has more than two faces (run remove_non_manifolds first)");
      e.face[e.face[0] < 0 ? 0 : 1] = static_cast<int32_t>(f);
    }
  }
  const int64_t ne = static_cast<int64_t>(info.size());
  std::vector<double> dihedral(static_cast<size_t>(ne), 0.0);  // boundary edges never flip
  for (int64_t k = 0; k < ne; ++k) {
    if (info[k].face[1] < 0) continue;
    const auto n0 = face_normal(vs, &faces[3 * info[k].face[0]]);
    const auto n1 = face_normal(vs, &faces[3 * info[k].face[1]]);
    const double d = n0[0] * n1[0] + n0[1] * n1[1] + n0[2] * n1[2];
    dihedral[k] = kPi - std::acos(std::clamp(d, -1.0, 1.0));
  }

  const std::vector<int> order = make_order(static_cast<int>(ne));
  const int64_t target = static_cast<int64_t>(p * static_cast<double>(ne));
  int64_t flipped = 0;
  for (int k : order) {
    if (flipped >= target) break;
    EdgeFaces& e = info[k];
    if (dihedral[k] <= kFlipDihedralThreshold || e.face[1] < 0) continue;
    int32_t* fa = &faces[3 * e.face[0]];
    int32_t* fb = &faces[3 * e.face[1]];
    const int32_t pa = apex(fa, e.lo, e.hi), pb = apex(fb, e.lo, e.hi);
    if (pa < 0 || pb < 0 || pa == pb) continue;  // e.g. two faces on the same three vertices: no other diagonal
    const int32_t n0 = std::min(pa, pb), n1 = std::max(pa, pb);
    if (ids.find(n0, n1) >= 0) continue;
    if (!(triangle_area(&vs[3 * e.hi], &vs[3 * n0], &vs[3 * n1]) > 0) ||
        !(triangle_area(&vs[3 * e.lo], &vs[3 * n0], &vs[3 * n1]) > 0)) {
      continue;
    }
    ids.erase(e.lo, e.hi);
    ids.insert(n0, n1, k);
    replace_corner(fa, e.lo, pb);  // face a gives up lo, face b gives up hi
    replace_corner(fb, e.hi, pa);
    e.lo = n0, e.hi = n1;
    // The side each face took over from the other now lists it instead.
    for (int side = 0; side < 2; ++side) {
      const int32_t self = e.face[side], other = e.face[1 - side];
      const int32_t* c = &faces[3 * self];
      for (int i = 0; i < 3; ++i) {
        const int32_t lo = std::min(c[i], c[(i + 1) % 3]), hi = std::max(c[i], c[(i + 1) % 3]);
        if (lo == n0 && hi == n1) continue;
        EdgeFaces& nb = info[ids.find(lo, hi)];
        for (int32_t& g : nb.face) {
          if (g == other) g = self;
        }
      }
    }
    ++flipped;
  }
  return flipped;
}

}  // namespace

void scale_verts(std::vector<double>& vertices, Rng& rng) {
  for (int axis = 0; axis < 3; ++axis) {
    const double s = rng.normal(1.0, 0.1);
    for (size_t i = axis; i < vertices.size(); i += 3) vertices[i] *= s;
  }
}

int64_t flip_edges(const std::vector<double>& vs, std::vector<int32_t>& faces, double p, Rng& rng) {
  return flip_in_order(vs, faces, p, [&rng](int n) { return rng.permutation(n); });
}

int64_t flip_edges(const std::vector<double>& vs, std::vector<int32_t>& faces, double p,
                   const std::vector<int>& order) {
  return flip_in_order(vs, faces, p, [&order](int n) {
    std::vector<char> seen(static_cast<size_t>(n), 0);
    GEOGRAD_CHECK(static_cast<int>(order.size()) == n, "flip_edges: the order lists ", order.size(),
                  " edges, the mesh has ", n);
    for (int k : order) {
      GEOGRAD_CHECK(k >= 0 && k < n && !seen[k], "flip_edges: the order is not a permutation of 0..", n - 1);
      seen[k] = 1;
    }
    return order;
  });
}

int64_t slide_verts(EdgeMesh& mesh, const std::vector<int32_t>& points, double p, FeatureMode mode, Rng& rng) {
  const std::vector<double> dihedral = dihedral_angles(mesh, points, mode);
  const VertexEdges ve = vertex_edges(mesh);
  const int64_t nv = mesh.num_vertices();
  const std::vector<int> order = rng.permutation(static_cast<int>(nv));
  const int64_t target = static_cast<int64_t>(p * static_cast<double>(nv));
  int64_t moved = 0;
  for (int v : order) {
    if (moved >= target) break;
    const int32_t begin = ve.offsets[v], degree = ve.offsets[v + 1] - begin;
    if (degree == 0) continue;
    double flattest = dihedral[ve.edges[begin]];
    for (int32_t i = 1; i < degree; ++i) flattest = std::min(flattest, dihedral[ve.edges[begin + i]]);
    if (!(flattest > kSlideDihedralThreshold)) continue;
    const int32_t e = ve.edges[begin + static_cast<int32_t>(rng.below(static_cast<uint64_t>(degree)))];
    const int32_t to = mesh.edges[2 * e] == v ? mesh.edges[2 * e + 1] : mesh.edges[2 * e];
    const double t = rng.uniform(0.2, 0.5);
    for (int k = 0; k < 3; ++k) {
      double& x = mesh.vertices[3 * v + k];
      x += t * (mesh.vertices[3 * to + k] - x);
    }
    ++moved;
  }
  return moved;
}

}  // namespace geograd::mesh
