#pragma once
// Meshes made in the tests: a planar grid, an icosphere and an open cylinder,
// all counter-clockwise seen from outside (or from +z).
#include <array>
#include <cmath>
#include <map>
#include <utility>

#include "geograd/io/mesh_io.h"

namespace geograd::testing {

// (n + 1) x (n + 1) vertices on [0, size]^2 at z = 0.
inline io::TriangleSoup grid_mesh(int n, double size = 1.0) {
  io::TriangleSoup m;
  m.source = "grid";
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.vertices.insert(m.vertices.end(), {size * i / n, size * j / n, 0.0});
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      m.faces.insert(m.faces.end(), {a, b, d, a, d, c});
    }
  return m;
}

// An icosahedron subdivided `levels` times, projected on the sphere of radius r.
inline io::TriangleSoup icosphere(int levels, double r) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<std::array<double, 3>> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                                          {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<int32_t, 3>> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                           {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                           {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                           {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int32_t, int32_t>, int32_t> mid;
    auto middle = [&](int32_t a, int32_t b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back({(v[a][0] + v[b][0]) / 2, (v[a][1] + v[b][1]) / 2, (v[a][2] + v[b][2]) / 2});
      return mid[key] = static_cast<int32_t>(v.size() - 1);
    };
    std::vector<std::array<int32_t, 3>> next;
    for (const auto& [a, b, c] : f) {
      const int32_t ab = middle(a, b), bc = middle(b, c), ca = middle(c, a);
      next.insert(next.end(), {{a, ab, ca}, {b, bc, ab}, {c, ca, bc}, {ab, bc, ca}});
    }
    f = std::move(next);
  }
  io::TriangleSoup m;
  m.source = "icosphere";
  for (const auto& p : v) {
    const double len = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    m.vertices.insert(m.vertices.end(), {r * p[0] / len, r * p[1] / len, r * p[2] / len});
  }
  for (const auto& t : f) m.faces.insert(m.faces.end(), t.begin(), t.end());
  return m;
}

// An open tube of radius r around the z axis, `around` x (`along` + 1) vertices,
// z in [0, height].
inline io::TriangleSoup cylinder(int around, int along, double r, double height) {
  io::TriangleSoup m;
  m.source = "cylinder";
  const double pi = std::acos(-1.0);
  for (int j = 0; j <= along; ++j)
    for (int i = 0; i < around; ++i)
      m.vertices.insert(m.vertices.end(), {r * std::cos(2 * pi * i / around), r * std::sin(2 * pi * i / around),
                                           height * j / along});
  for (int j = 0; j < along; ++j)
    for (int i = 0; i < around; ++i) {
      const int a = j * around + i, b = j * around + (i + 1) % around, c = a + around, d = b + around;
      m.faces.insert(m.faces.end(), {a, b, d, a, d, c});
    }
  return m;
}

}  // namespace geograd::testing
