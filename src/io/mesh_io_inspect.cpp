// Topology and size counts of a mesh file, for `geograd info`.
#include <algorithm>
#include <numeric>

#include "mesh_io_detail.h"

namespace geograd::io {

namespace {

int32_t find_root(std::vector<int32_t>& parent, int32_t v) {
  while (parent[v] != v) v = parent[v] = parent[parent[v]];
  return v;
}

// Zero vector area (fan from the first corner) or a corner used twice.
bool degenerate(const PolygonSoup& s, int64_t f) {
  const int32_t* c = s.face_indices.data() + s.face_offsets[f];
  const int64_t k = s.corners(f);
  for (int64_t i = 0; i < k; ++i) {
    for (int64_t j = i + 1; j < k; ++j) {
      if (c[i] == c[j]) return true;
    }
  }
  const double* p0 = &s.vertices[3 * c[0]];
  double area[3] = {0, 0, 0};
  for (int64_t i = 1; i + 1 < k; ++i) {
    const double* p1 = &s.vertices[3 * c[i]];
    const double* p2 = &s.vertices[3 * c[i + 1]];
    const double a[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
    const double b[3] = {p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
    area[0] += a[1] * b[2] - a[2] * b[1];
    area[1] += a[2] * b[0] - a[0] * b[2];
    area[2] += a[0] * b[1] - a[1] * b[0];
  }
  return area[0] == 0 && area[1] == 0 && area[2] == 0;
}

}  // namespace

MeshStats mesh_stats(const PolygonSoup& s) {
  MeshStats st;
  const int64_t nv = s.num_vertices();
  st.vertices = nv;
  st.faces = s.num_faces();
  std::vector<uint64_t> sides;
  sides.reserve(s.face_indices.size());
  std::vector<int32_t> parent(static_cast<size_t>(nv));
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<char> used(static_cast<size_t>(nv), 0);
  for (int64_t f = 0; f < st.faces; ++f) {
    const int32_t* c = s.face_indices.data() + s.face_offsets[f];
    const int64_t k = s.corners(f);
    st.polygon_faces += k > 3;
    st.degenerate_faces += degenerate(s, f);
    for (int64_t i = 0; i < k; ++i) {
      const uint32_t a = static_cast<uint32_t>(c[i]), b = static_cast<uint32_t>(c[(i + 1) % k]);
      used[a] = 1;
      if (a == b) continue;  // a repeated corner has no side there
      sides.push_back((static_cast<uint64_t>(std::min(a, b)) << 32) | std::max(a, b));
      parent[find_root(parent, static_cast<int32_t>(a))] = find_root(parent, static_cast<int32_t>(b));
    }
  }
  std::sort(sides.begin(), sides.end());
  for (size_t i = 0; i < sides.size();) {
    size_t j = i;
    while (j < sides.size() && sides[j] == sides[i]) ++j;
    ++st.edges;
    st.boundary_edges += j - i == 1;
    st.non_manifold_edges += j - i > 2;
    i = j;
  }
  for (int64_t v = 0; v < nv; ++v) {
    if (!used[v]) ++st.isolated_vertices;
    else if (find_root(parent, static_cast<int32_t>(v)) == v) ++st.components;
  }
  for (int k = 0; k < 3; ++k) {
    st.bbox_min[k] = nv > 0 ? s.vertices[k] : 0.0;
    st.bbox_max[k] = st.bbox_min[k];
  }
  for (int64_t v = 0; v < nv; ++v) {
    for (int k = 0; k < 3; ++k) {
      st.bbox_min[k] = std::min(st.bbox_min[k], s.vertices[3 * v + k]);
      st.bbox_max[k] = std::max(st.bbox_max[k], s.vertices[3 * v + k]);
    }
  }
  return st;
}

MeshStats inspect_mesh(const std::string& path) { return mesh_stats(read_polygons(path)); }

}  // namespace geograd::io
