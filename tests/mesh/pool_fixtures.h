#pragma once
// Meshes for the MeshConv / MeshPool / MeshUnpool tests (and the gradcheck cases
// in tests/ops/mesh_cases.cpp): generated vertex/face arrays, turned into
// EdgeMesh by the library's own MeshCNN edge-table builder.
//   icosphere(k):   closed, genus 0, 30 * 4^k edges, all vertices valence 5 or 6
//   torus(n, m):    closed, genus 1 (Euler 0), n x m grid, 3nm edges
//   grid(n, m):     an open n x m patch (a boundary all round), 3nm + n + m edges
//   with_valence3:  any of these with one face split at its centroid, so the new
//                   vertex has valence 3
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "geograd/core/random.h"
#include "geograd/mesh/edge_table.h"
#include "geograd/mesh/mesh_topology.h"

namespace geograd::testing {

struct Soup {
  std::string name;
  std::vector<double> vertices;  // V x 3
  std::vector<int32_t> faces;    // F x 3
};

inline Soup icosphere(int levels) {
  const double p = (1 + std::sqrt(5.0)) / 2;
  Soup s{"icosphere" + std::to_string(levels),
         {-1, p, 0, 1, p, 0, -1, -p, 0, 1, -p, 0, 0, -1, p, 0, 1, p,
          0, -1, -p, 0, 1, -p, p, 0, -1, p, 0, 1, -p, 0, -1, -p, 0, 1},
         {0, 11, 5, 0, 5, 1, 0, 1, 7, 0, 7, 10, 0, 10, 11, 1, 5, 9, 5, 11, 4, 11, 10, 2, 10, 7, 6, 7, 1, 8,
          3, 9, 4, 3, 4, 2, 3, 2, 6, 3, 6, 8, 3, 8, 9, 4, 9, 5, 2, 4, 11, 6, 2, 10, 8, 6, 7, 9, 8, 1}};
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<int32_t, int32_t>, int32_t> middle;
    auto mid = [&](int32_t a, int32_t b) {
      auto key = std::minmax(a, b);
      auto it = middle.find(key);
      if (it != middle.end()) return it->second;
      const int32_t id = static_cast<int32_t>(s.vertices.size() / 3);
      double m[3], n = 0;
      for (int k = 0; k < 3; ++k) m[k] = (s.vertices[3 * a + k] + s.vertices[3 * b + k]) / 2, n += m[k] * m[k];
      for (int k = 0; k < 3; ++k) s.vertices.push_back(m[k] / std::sqrt(n) * p);
      return middle[key] = id;
    };
    std::vector<int32_t> next;
    for (size_t f = 0; f < s.faces.size(); f += 3) {
      const int32_t a = s.faces[f], b = s.faces[f + 1], c = s.faces[f + 2];
      const int32_t ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
      next.insert(next.end(), {a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca});
    }
    s.faces = std::move(next);
  }
  return s;
}

// n x m quads, each split into two triangles; wraps around in both directions
// (torus) or in neither (open grid).
inline Soup quad_grid(int n, int m, bool wrap) {
  Soup s{(wrap ? "torus" : "grid") + std::to_string(n) + "x" + std::to_string(m), {}, {}};
  const int rows = wrap ? n : n + 1, cols = wrap ? m : m + 1;
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) {
      if (wrap) {
        const double u = 2 * M_PI * i / n, v = 2 * M_PI * j / m;
        s.vertices.insert(s.vertices.end(), {(2 + 0.7 * std::cos(v)) * std::cos(u), (2 + 0.7 * std::cos(v)) * std::sin(u),
                                             0.7 * std::sin(v)});
      } else {
        s.vertices.insert(s.vertices.end(), {double(i), double(j), 0.1 * std::sin(i + 2.0 * j)});
      }
    }
  auto id = [&](int i, int j) { return static_cast<int32_t>((i % rows) * cols + (j % cols)); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const int32_t v00 = id(i, j), v10 = id(i + 1, j), v11 = id(i + 1, j + 1), v01 = id(i, j + 1);
      s.faces.insert(s.faces.end(), {v00, v10, v11, v00, v11, v01});
    }
  return s;
}
inline Soup torus(int n, int m) { return quad_grid(n, m, true); }
inline Soup grid(int n, int m) { return quad_grid(n, m, false); }

// Splits face f at its centroid into three faces (same orientation).
inline Soup with_valence3(Soup s, int f) {
  const int32_t a = s.faces[3 * f], b = s.faces[3 * f + 1], c = s.faces[3 * f + 2];
  const int32_t o = static_cast<int32_t>(s.vertices.size() / 3);
  for (int k = 0; k < 3; ++k)
    s.vertices.push_back((s.vertices[3 * a + k] + s.vertices[3 * b + k] + s.vertices[3 * c + k]) / 3);
  s.faces[3 * f + 2] = o;  // (a, b, o)
  s.faces.insert(s.faces.end(), {b, c, o, c, a, o});
  s.name += "_split" + std::to_string(f);
  return s;
}

inline mesh::EdgeMesh edge_mesh(const Soup& s) { return mesh::build_edge_mesh(s.name, s.vertices, s.faces); }
inline mesh::MeshTopology topology(const Soup& s) { return mesh::make_topology(edge_mesh(s)); }
inline std::vector<mesh::MeshTopology> topologies(const std::vector<Soup>& soups) {
  std::vector<mesh::MeshTopology> b;
  for (const Soup& s : soups) b.push_back(topology(s));
  return b;
}

// The edge joining vertices u and v, or -1.
inline int32_t edge_between(const mesh::MeshTopology& t, int32_t u, int32_t v) {
  for (int32_t e = 0; e < t.num_edges(); ++e)
    if ((t.edges[2 * e] == u && t.edges[2 * e + 1] == v) || (t.edges[2 * e] == v && t.edges[2 * e + 1] == u)) return e;
  return -1;
}

// (1, E, 2) float64 features whose squared norms order the pool: the listed
// edges get the given rows, every other edge a row with a norm above 8.
inline Tensor keyed_features(int64_t E, const std::vector<std::pair<int32_t, std::array<double, 2>>>& rows,
                             uint64_t seed = 1) {
  Rng rng(seed);
  Tensor x = Tensor::empty(Shape{1, E, 2}, DType::F64);
  double* p = x.data<double>();
  for (int64_t e = 0; e < E; ++e) p[2 * e] = 3 + rng.uniform(), p[2 * e + 1] = rng.uniform();
  for (const auto& [e, v] : rows) p[2 * e] = v[0], p[2 * e + 1] = v[1];
  return x;
}

// Uniform in [-1, 1), from its own generator (independent of the global one).
inline Tensor random_tensor(const Shape& shape, DType t, uint64_t seed) {
  Rng rng(seed);
  Tensor x = Tensor::empty(shape, t);
  for (int64_t i = 0; i < x.numel(); ++i) {
    const double v = rng.uniform(-1, 1);
    if (t == DType::F64) x.data<double>()[i] = v; else x.data<float>()[i] = static_cast<float>(v);
  }
  return x;
}

}  // namespace geograd::testing
