// Marching cubes over a dense grid (see recon/marching_cubes.h): slabs of cube
// layers in parallel, each welding its vertices through per-plane tables of grid
// edges, then the slabs joined where they share a plane of grid points.
#include "geograd/recon/marching_cubes.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "geograd/core/error.h"
#include "geograd/core/parallel.h"
#include "marching_cubes_table.h"

namespace geograd::recon {
namespace {

// What one slab of cube layers [z0, z1) makes, vertex ids its own.
struct Slab {
  std::vector<double> vertices;
  std::vector<int32_t> faces;
  std::vector<int32_t> bottom, top;  // the vertex on each x / y grid edge of planes z0 and z1, or -1
};

class SlabMesher {
 public:
  SlabMesher(const ScalarGrid& g, double level) : g_(g), level_(level) {
    nx_ = g.size[0], ny_ = g.size[1];
    for (int c = 0; c < 8; ++c) offset_[c] = (c & 1) + nx_ * ((c >> 1 & 1) + ny_ * (c >> 2 & 1));
  }

  Slab run(int64_t z0, int64_t z1) {
    Slab s;
    const int64_t plane = 2 * nx_ * ny_;
    std::vector<int32_t> lower(plane, -1), upper(plane, -1), vertical(nx_ * ny_, -1);
    for (int64_t z = z0; z < z1; ++z) {
      std::fill(upper.begin(), upper.end(), -1);
      std::fill(vertical.begin(), vertical.end(), -1);
      std::array<int32_t*, 3> slots{lower.data(), upper.data(), vertical.data()};
      for (int64_t y = 0; y + 1 < ny_; ++y) {
        // Moving along x, the cube keeps its x = 1 corners as its x = 0 ones: 4 new values per cube.
        const float* row = g_.values.data() + nx_ * (y + ny_ * z);
        int signs = 0;
        for (int c = 0; c < 8; c += 2) signs |= (row[offset_[c]] < level_) << (c + 1);
        for (int64_t x = 0; x + 1 < nx_; ++x) {
          signs >>= 1;
          for (int c = 1; c < 8; c += 2) signs |= (row[x + offset_[c]] < level_) << c;
          if (signs != 0 && signs != 255) cube(x, y, z, signs & 255, slots, s);
          signs &= 0xAA;
        }
      }
      if (z == z0) s.bottom = lower;
      std::swap(lower, upper);
    }
    s.top = std::move(lower);
    return s;
  }

 private:
  // A cube the level set crosses (signs: bit c for an inside corner c).
  void cube(int64_t x, int64_t y, int64_t z, int signs, const std::array<int32_t*, 3>& slots, Slab& s) {
    const float* base = g_.values.data() + x + nx_ * (y + ny_ * z);
    std::array<double, 8> v;
    for (int c = 0; c < 8; ++c) v[c] = static_cast<double>(base[offset_[c]]) - level_;
    int face_bits = 0;
    for (int ambiguous = mc::ambiguous_faces(signs), f = 0; ambiguous; ++f, ambiguous >>= 1) {
      if (!(ambiguous & 1)) continue;
      const auto& k = mc::cube_faces()[f].corners;
      const bool first_inside = v[k[0]] < 0;
      const double inside = first_inside ? v[k[0]] * v[k[2]] : v[k[1]] * v[k[3]];
      const double outside = first_inside ? v[k[1]] * v[k[3]] : v[k[0]] * v[k[2]];
      if (inside > outside) face_bits |= 1 << f;
    }
    const mc::CubeCase& cc = mc::cube_case(signs, face_bits);
    std::array<int32_t, 12> id;
    for (int i = 0; i < cc.loops[cc.num_loops - 1].begin + cc.loops[cc.num_loops - 1].size; ++i)
      id[i] = edge_vertex(x, y, z, cc.edges[i], v, slots, s);
    for (int l = 0; l < cc.num_loops; ++l) {
      const mc::Loop& loop = cc.loops[l];
      const int32_t* p = id.data() + loop.begin;
      if (loop.size == 3) {
        triangle(s, p[0], p[1], p[2]);
      } else if (loop.size == 4 && (loop.split[0] || loop.split[1])) {
        const int d = !loop.split[0] || (loop.split[1] && length2(s, p[1], p[3]) < length2(s, p[0], p[2]));
        triangle(s, p[d], p[d + 1], p[d + 2]);
        triangle(s, p[d], p[d + 2], p[(d + 3) % 4]);
      } else {
        const int32_t centre = centre_vertex(x, y, z, p, loop.size, v, s);
        for (int i = 0; i < loop.size; ++i) triangle(s, centre, p[i], p[(i + 1) % loop.size]);
      }
    }
  }

  int32_t edge_vertex(int64_t x, int64_t y, int64_t z, int e, const std::array<double, 8>& v,
                      const std::array<int32_t*, 3>& slots, Slab& s) {
    const mc::CubeEdge& E = mc::cube_edges()[e];
    const int64_t px = x + (E.from & 1), py = y + (E.from >> 1 & 1), up = E.from >> 2 & 1;
    int32_t& slot = E.axis == 2 ? slots[2][px + nx_ * py] : slots[up][E.axis * nx_ * ny_ + px + nx_ * py];
    if (slot >= 0) return slot;
    const double t = v[E.from] / (v[E.from] - v[E.to]);
    std::array<double, 3> p{double(px), double(py), double(z + up)};
    p[E.axis] += t;
    return slot = add_vertex(s, p);
  }

  // The loop's centroid moved by Newton steps onto the level set of the cube's
  // trilinear interpolant (staying in the cube).
  int32_t centre_vertex(int64_t x, int64_t y, int64_t z, const int32_t* loop, int n, const std::array<double, 8>& v,
                        Slab& s) {
    std::array<double, 3> q{0, 0, 0};
    const std::array<double, 3> corner{double(x), double(y), double(z)};
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < 3; ++k) q[k] += (s.vertices[3 * loop[i] + k] - g_.origin[k]) / g_.spacing[k] / n - corner[k] / n;
    for (int it = 0; it < 4; ++it) {
      double f = 0;
      std::array<double, 3> grad{0, 0, 0};
      for (int c = 0; c < 8; ++c) {
        std::array<double, 3> w, dw;
        for (int k = 0; k < 3; ++k) {
          const bool hi = c >> k & 1;
          w[k] = hi ? q[k] : 1 - q[k];
          dw[k] = hi ? 1 : -1;
        }
        f += v[c] * w[0] * w[1] * w[2];
        grad[0] += v[c] * dw[0] * w[1] * w[2];
        grad[1] += v[c] * w[0] * dw[1] * w[2];
        grad[2] += v[c] * w[0] * w[1] * dw[2];
      }
      const double g2 = grad[0] * grad[0] + grad[1] * grad[1] + grad[2] * grad[2];
      if (!(g2 > 1e-30)) break;
      for (int k = 0; k < 3; ++k) q[k] = std::clamp(q[k] - f * grad[k] / g2, 0.0, 1.0);
    }
    for (int k = 0; k < 3; ++k) q[k] += corner[k];
    return add_vertex(s, q);
  }

  // p in grid units.
  int32_t add_vertex(Slab& s, const std::array<double, 3>& p) {
    const int64_t id = static_cast<int64_t>(s.vertices.size() / 3);
    GEOGRAD_CHECK(id < std::numeric_limits<int32_t>::max(), "marching_cubes: more than 2^31 vertices");
    for (int k = 0; k < 3; ++k) s.vertices.push_back(g_.origin[k] + g_.spacing[k] * p[k]);
    return static_cast<int32_t>(id);
  }

  static double length2(const Slab& s, int32_t a, int32_t b) {
    double d = 0;
    for (int k = 0; k < 3; ++k) d += (s.vertices[3 * a + k] - s.vertices[3 * b + k]) * (s.vertices[3 * a + k] - s.vertices[3 * b + k]);
    return d;
  }

  static void triangle(Slab& s, int32_t a, int32_t b, int32_t c) { s.faces.insert(s.faces.end(), {a, b, c}); }

  const ScalarGrid& g_;
  double level_;
  int64_t nx_, ny_;
  std::array<int64_t, 8> offset_;
};

void check_grid(const ScalarGrid& g, double level) {
  GEOGRAD_CHECK(std::isfinite(level), "marching_cubes: the level ", level, " is not finite");
  for (int k = 0; k < 3; ++k) {
    GEOGRAD_CHECK(g.size[k] >= 2, "marching_cubes: ", g.size[k], " grid points along axis ", k, " (need 2 or more)");
    GEOGRAD_CHECK(g.spacing[k] > 0 && std::isfinite(g.spacing[k]) && std::isfinite(g.origin[k]),
                  "marching_cubes: spacing ", g.spacing[k], " and origin ", g.origin[k], " along axis ", k);
  }
  const int64_t n = g.size[0] * g.size[1] * g.size[2];
  GEOGRAD_CHECK(static_cast<int64_t>(g.values.size()) == n, "marching_cubes: ", g.values.size(), " values for a ",
                g.size[0], " x ", g.size[1], " x ", g.size[2], " grid");
  const auto nan = std::find_if(g.values.begin(), g.values.end(), [](float x) { return std::isnan(x); });
  if (nan != g.values.end()) {
    const int64_t i = nan - g.values.begin();
    GEOGRAD_CHECK(false, "marching_cubes: the value at grid point (", i % g.size[0], ", ", i / g.size[0] % g.size[1],
                  ", ", i / (g.size[0] * g.size[1]), ") is NaN");
  }
}

}  // namespace

IsoSurface marching_cubes(const ScalarGrid& grid, double level) {
  check_grid(grid, level);
  const int64_t layers = grid.size[2] - 1;
  const int64_t num_slabs = std::min<int64_t>(layers, std::max(1, num_threads()));
  std::vector<Slab> slabs(num_slabs);
  parallel_for(num_slabs, 1, [&](int64_t begin, int64_t end) {
    SlabMesher mesher(grid, level);
    for (int64_t i = begin; i < end; ++i) slabs[i] = mesher.run(layers * i / num_slabs, layers * (i + 1) / num_slabs);
  });
  // Join: a slab's vertices on its bottom plane are the previous slab's on its top plane.
  IsoSurface out;
  std::vector<int32_t> previous_top;  // global vertex ids on the last slab's top plane
  for (Slab& s : slabs) {
    const int64_t n = static_cast<int64_t>(s.vertices.size() / 3);
    std::vector<int32_t> global(n, -1);
    if (!previous_top.empty())
      for (size_t k = 0; k < s.bottom.size(); ++k)
        if (s.bottom[k] >= 0) global[s.bottom[k]] = previous_top[k];
    for (int64_t i = 0; i < n; ++i) {
      if (global[i] >= 0) continue;
      GEOGRAD_CHECK(out.num_vertices() < std::numeric_limits<int32_t>::max(), "marching_cubes: more than 2^31 vertices");
      global[i] = static_cast<int32_t>(out.num_vertices());
      out.vertices.insert(out.vertices.end(), s.vertices.begin() + 3 * i, s.vertices.begin() + 3 * i + 3);
    }
    for (int32_t f : s.faces) out.faces.push_back(global[f]);
    previous_top.assign(s.top.size(), -1);
    for (size_t k = 0; k < s.top.size(); ++k)
      if (s.top[k] >= 0) previous_top[k] = global[s.top[k]];
    s = Slab();
  }
  return out;
}

}  // namespace geograd::recon
