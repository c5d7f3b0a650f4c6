// MeshCNN's face filter, edge numbering, gemm/sides and edge points
// (rules in geograd/mesh/edge_table.h).
#include "geograd/mesh/edge_table.h"

#include <algorithm>
#include <cmath>

#include "geograd/core/error.h"
#include "vertex_pair_map.h"

namespace geograd::mesh {

double triangle_area(const double* a, const double* b, const double* c) {
  const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double w[3] = {c[0] - b[0], c[1] - b[1], c[2] - b[2]};
  const double n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
  return 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
}

FaceFilter remove_non_manifolds(const std::vector<double>& vertices, const std::vector<int32_t>& faces) {
  const int64_t nf = static_cast<int64_t>(faces.size() / 3);
  detail::VertexPairMap half_edges(static_cast<int64_t>(vertices.size() / 3), 3 * nf);
  FaceFilter out;
  out.faces.reserve(faces.size());
  for (int64_t f = 0; f < nf; ++f) {
    const int32_t* c = &faces[3 * f];
    if (triangle_area(&vertices[3 * c[0]], &vertices[3 * c[1]], &vertices[3 * c[2]]) == 0.0) {
      out.dropped_zero_area.push_back(f);
      continue;
    }
    int reused = -1;
    for (int i = 0; i < 3 && reused < 0; ++i) {
      if (half_edges.find(c[i], c[(i + 1) % 3]) >= 0) reused = i;
    }
    if (reused >= 0) {
      const int32_t from = c[reused], to = c[(reused + 1) % 3];
      out.dropped_reused_half_edge.push_back({f, from, to, half_edges.find(to, from) >= 0});
      continue;
    }
    for (int i = 0; i < 3; ++i) half_edges.insert(c[i], c[(i + 1) % 3], 1);
    out.faces.insert(out.faces.end(), c, c + 3);
  }
  return out;
}

EdgeMesh build_edge_mesh(std::string source, std::vector<double> vertices, std::vector<int32_t> faces) {
  EdgeMesh m;
  m.source = std::move(source);
  m.vertices = std::move(vertices);
  m.faces = std::move(faces);
  const int64_t nf = m.num_faces();
  detail::VertexPairMap ids(m.num_vertices(), 3 * nf / 2 + 3);
  std::vector<int32_t> filled;  // neighbour slots used so far per edge (0, 2 or 4)
  double total_area = 0;
  for (int64_t f = 0; f < nf; ++f) {
    const int32_t* c = &m.faces[3 * f];
    int32_t key[3];
    for (int i = 0; i < 3; ++i) {
      const int32_t a = std::min(c[i], c[(i + 1) % 3]), b = std::max(c[i], c[(i + 1) % 3]);
      key[i] = ids.find(a, b);
      if (key[i] < 0) {
        key[i] = static_cast<int32_t>(m.edges.size() / 2);
        ids.insert(a, b, key[i]);
        m.edges.insert(m.edges.end(), {a, b});
        m.gemm.insert(m.gemm.end(), {-1, -1, -1, -1});
        m.sides.insert(m.sides.end(), {-1, -1, -1, -1});
        m.edge_areas.push_back(0.0);
        filled.push_back(0);
      }
    }
    const double area = triangle_area(&m.vertices[3 * c[0]], &m.vertices[3 * c[1]], &m.vertices[3 * c[2]]);
    total_area += area;
    for (int i = 0; i < 3; ++i) {
      const int32_t e = key[i];
      GEOGRAD_CHECK(filled[e] < 4, m.source, ": edge between vertices ", m.edges[2 * e], " and ", m.edges[2 * e + 1],
                    " (0-based) has more than two faces (face ", f,
                    " is the third); MeshCNN needs a manifold mesh: remove the extra faces");
      m.edge_areas[e] += area / 3;
      m.gemm[4 * e + filled[e]] = key[(i + 1) % 3];
      m.gemm[4 * e + filled[e] + 1] = key[(i + 2) % 3];
      filled[e] += 2;
    }
    for (int i = 0; i < 3; ++i) {
      const int32_t e = key[i];
      m.sides[4 * e + filled[e] - 2] = filled[key[(i + 1) % 3]] - 1;
      m.sides[4 * e + filled[e] - 1] = filled[key[(i + 2) % 3]] - 2;
    }
  }
  if (total_area > 0) {
    for (double& a : m.edge_areas) a /= total_area;
  }
  return m;
}

std::vector<int32_t> edge_points(const EdgeMesh& m) {
  const int64_t ne = m.num_edges();
  std::vector<int32_t> out(4 * static_cast<size_t>(ne));
  auto edge = [&m](int32_t e) { return &m.edges[2 * e]; };
  auto contains = [](const int32_t* edge, int32_t v) { return edge[0] == v || edge[1] == v; };
  for (int64_t e = 0; e < ne; ++e) {
    const int32_t* g = &m.gemm[4 * e];
    GEOGRAD_CHECK(g[0] >= 0 || g[2] >= 0, m.source, ": edge ", e, " has no face");
    // One face's two other edges per side; a missing side repeats the other.
    const int32_t* b = edge(g[0] >= 0 ? g[0] : g[2]);
    const int32_t* c = edge(g[0] >= 0 ? g[1] : g[3]);
    const int32_t* d = edge(g[2] >= 0 ? g[2] : g[0]);
    const int32_t* f = edge(g[2] >= 0 ? g[3] : g[1]);
    const int32_t* a = edge(static_cast<int32_t>(e));
    const int first = contains(b, a[1]) ? 1 : 0;
    out[4 * e + 0] = a[first];
    out[4 * e + 1] = a[1 - first];
    out[4 * e + 2] = b[contains(c, b[1]) ? 1 : 0];
    out[4 * e + 3] = d[contains(f, d[1]) ? 1 : 0];
  }
  return out;
}

VertexEdges vertex_edges(const EdgeMesh& m) {
  VertexEdges ve;
  const int64_t nv = m.num_vertices();
  ve.offsets.assign(static_cast<size_t>(nv) + 1, 0);
  for (int32_t v : m.edges) ++ve.offsets[v + 1];
  for (int64_t v = 0; v < nv; ++v) ve.offsets[v + 1] += ve.offsets[v];
  ve.edges.resize(m.edges.size());
  std::vector<int32_t> next(ve.offsets.begin(), ve.offsets.end() - 1);
  for (int32_t e = 0; e < static_cast<int32_t>(m.num_edges()); ++e) {
    ve.edges[next[m.edges[2 * e]]++] = e;
    ve.edges[next[m.edges[2 * e + 1]]++] = e;
  }
  return ve;
}

}  // namespace geograd::mesh
