#pragma once
// Small meshes with known answers for recon's tests, built in code.
#include <array>
#include <cmath>
#include <map>
#include <utility>

#include "geograd/io/mesh_io.h"

namespace geograd::testing {

inline io::TriangleSoup soup(std::vector<double> vertices, std::vector<int32_t> faces, const std::string& name) {
  io::TriangleSoup s;
  s.source = name;
  s.vertices = std::move(vertices);
  s.faces = std::move(faces);
  return s;
}

// Both meshes in one (b's indices shifted).
inline io::TriangleSoup concat(const io::TriangleSoup& a, const io::TriangleSoup& b) {
  io::TriangleSoup s = a;
  s.source = a.source + "+" + b.source;
  s.vertices.insert(s.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (int32_t v : b.faces) s.faces.push_back(v + static_cast<int32_t>(a.num_vertices()));
  return s;
}

// The axis-aligned box [lo, hi]^3, each square split into two right isosceles
// triangles, faces outward.
inline io::TriangleSoup box(double lo, double hi) {
  std::vector<double> v;
  for (int i = 0; i < 8; ++i)
    for (int k = 0; k < 3; ++k) v.push_back((i >> k) & 1 ? hi : lo);
  // Vertex i has x = bit 0, y = bit 1, z = bit 2.
  return soup(v, {0, 2, 3, 0, 3, 1,  4, 5, 7, 4, 7, 6,  0, 1, 5, 0, 5, 4,
                  2, 6, 7, 2, 7, 3,  0, 4, 6, 0, 6, 2,  1, 3, 7, 1, 7, 5},
              "box");
}

inline io::TriangleSoup tetrahedron(double dx) {
  return soup({dx, 0, 0, dx + 1, 0, 0, dx, 1, 0, dx, 0, 1}, {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3}, "tetrahedron");
}

// The icosahedron subdivided `levels` times, vertices on the sphere of `radius`.
inline io::TriangleSoup icosphere(int levels, double radius = 1) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<std::array<double, 3>> p = {{-1, t, 0}, {1, t, 0},   {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                                          {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<int32_t, 3>> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                           {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                           {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                           {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int32_t, int32_t>, int32_t> middle;
    auto mid = [&](int32_t a, int32_t b) {
      const auto key = std::minmax(a, b);
      auto it = middle.find(key);
      if (it != middle.end()) return it->second;
      p.push_back({(p[a][0] + p[b][0]) / 2, (p[a][1] + p[b][1]) / 2, (p[a][2] + p[b][2]) / 2});
      return middle[key] = static_cast<int32_t>(p.size() - 1);
    };
    std::vector<std::array<int32_t, 3>> next;
    for (const auto& [a, b, c] : f) {
      const int32_t ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
      next.insert(next.end(), {{a, ab, ca}, {b, bc, ab}, {c, ca, bc}, {ab, bc, ca}});
    }
    f = std::move(next);
  }
  std::vector<double> v;
  for (const auto& q : p) {
    const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
    for (double x : q) v.push_back(radius * x / n);
  }
  std::vector<int32_t> faces;
  for (const auto& t3 : f) faces.insert(faces.end(), t3.begin(), t3.end());
  return soup(v, faces, "icosphere");
}

// (u, v) grid of nu x nv quads, each split in two; closed in u and/or v.
inline std::vector<int32_t> grid_faces(int nu, int nv, bool wrap_u, bool wrap_v) {
  const int cols = wrap_u ? nu : nu + 1, rows = wrap_v ? nv : nv + 1;
  auto id = [&](int i, int j) { return static_cast<int32_t>((j % rows) * cols + (i % cols)); };
  std::vector<int32_t> f;
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const int32_t a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      f.insert(f.end(), {a, b, c, a, c, d});
    }
  return f;
}

inline io::TriangleSoup torus(int nu, int nv, double R = 1, double r = 0.3) {
  std::vector<double> v;
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const double u = 2 * M_PI * i / nu, w = 2 * M_PI * j / nv;
      v.insert(v.end(), {(R + r * std::cos(w)) * std::cos(u), (R + r * std::cos(w)) * std::sin(u), r * std::sin(w)});
    }
  return soup(v, grid_faces(nu, nv, true, true), "torus");
}

// The square [0, size]^2 in z = 0 as an n x n grid: one boundary loop.
inline io::TriangleSoup open_grid(int n, double size = 1) {
  std::vector<double> v;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) v.insert(v.end(), {size * i / n, size * j / n, 0});
  return soup(v, grid_faces(n, n, false, false), "grid");
}

// An open tube of radius r around the z axis, `around` x (`along` + 1) vertices,
// z in [0, height], faces outward.
inline io::TriangleSoup cylinder(int around, int along, double r, double height) {
  std::vector<double> v;
  for (int j = 0; j <= along; ++j)
    for (int i = 0; i < around; ++i)
      v.insert(v.end(), {r * std::cos(2 * M_PI * i / around), r * std::sin(2 * M_PI * i / around), height * j / along});
  return soup(v, grid_faces(around, along, true, false), "cylinder");
}

}  // namespace geograd::testing
