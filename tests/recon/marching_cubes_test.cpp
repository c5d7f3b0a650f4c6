// marching_cubes: closed, manifold, consistently oriented meshes of the right
// topology for closed level sets, ambiguous grids included; vertices on the level
// set; the same mesh at any thread count.
#include "geograd/recon/marching_cubes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>

#include "geograd/core/error.h"
#include "geograd/core/parallel.h"
#include "geograd/core/random.h"
#include "geograd/recon/mesh_quality.h"
#include "test_meshes.h"

namespace geograd::recon {
namespace {

using Field = std::function<double(double, double, double)>;

// n^3 points over [lo, hi]^3.
ScalarGrid sample(const Field& f, int64_t n, double lo = -1, double hi = 1) {
  ScalarGrid g;
  g.size = {n, n, n};
  g.origin = {lo, lo, lo};
  const double h = (hi - lo) / double(n - 1);
  g.spacing = {h, h, h};
  for (int64_t z = 0; z < n; ++z)
    for (int64_t y = 0; y < n; ++y)
      for (int64_t x = 0; x < n; ++x) g.values.push_back(static_cast<float>(f(lo + h * x, lo + h * y, lo + h * z)));
  return g;
}

// Grid points on the border set to `outside`, so every level set below it is closed.
void close_border(ScalarGrid& g, float outside) {
  for (int64_t z = 0; z < g.size[2]; ++z)
    for (int64_t y = 0; y < g.size[1]; ++y)
      for (int64_t x = 0; x < g.size[0]; ++x)
        if (x == 0 || y == 0 || z == 0 || x == g.size[0] - 1 || y == g.size[1] - 1 || z == g.size[2] - 1)
          g.values[x + g.size[0] * (y + g.size[1] * z)] = outside;
}

struct Topology {
  int64_t euler = 0;
  double volume = 0;  // signed: positive when faces wind outwards
};

// Every directed edge once and its reverse once (closed, edge-manifold, oriented),
// the faces around every vertex one cycle (vertex-manifold), no unused vertex.
Topology check_closed_manifold(const IsoSurface& m) {
  std::map<std::pair<int32_t, int32_t>, int> directed;
  std::vector<std::map<int32_t, int32_t>> fan(m.num_vertices());
  double volume = 0;
  for (int64_t f = 0; f < m.num_faces(); ++f) {
    const int32_t* t = &m.faces[3 * f];
    EXPECT_TRUE(t[0] != t[1] && t[1] != t[2] && t[0] != t[2]) << "face " << f << " repeats a corner";
    for (int i = 0; i < 3; ++i) {
      ++directed[{t[i], t[(i + 1) % 3]}];
      EXPECT_TRUE(fan[t[i]].emplace(t[(i + 1) % 3], t[(i + 2) % 3]).second) << "vertex " << t[i] << " fans twice";
    }
    const double* a = &m.vertices[3 * t[0]];
    const double* b = &m.vertices[3 * t[1]];
    const double* c = &m.vertices[3 * t[2]];
    volume += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
               a[2] * (b[0] * c[1] - b[1] * c[0])) / 6;
  }
  int64_t bad = 0;
  for (const auto& [e, count] : directed) {
    const auto twin = directed.find({e.second, e.first});
    if (count != 1 || twin == directed.end() || twin->second != 1) ++bad;
  }
  EXPECT_EQ(bad, 0) << "directed edges without exactly one twin";
  int64_t non_manifold = 0;
  for (int64_t v = 0; v < m.num_vertices(); ++v) {
    EXPECT_FALSE(fan[v].empty()) << "vertex " << v << " is in no face";
    if (fan[v].empty()) continue;
    int32_t at = fan[v].begin()->first;
    size_t steps = 0;
    do {
      const auto it = fan[v].find(at);
      if (it == fan[v].end()) break;
      at = it->second, ++steps;
    } while (at != fan[v].begin()->first && steps <= fan[v].size());
    if (steps != fan[v].size() || at != fan[v].begin()->first) ++non_manifold;
  }
  EXPECT_EQ(non_manifold, 0) << "vertices whose faces are not one fan";
  return {m.num_vertices() - static_cast<int64_t>(directed.size()) / 2 + m.num_faces(), volume};
}

double sphere(double x, double y, double z) { return std::sqrt(x * x + y * y + z * z) - 0.7; }
double torus(double x, double y, double z) {
  const double q = std::sqrt(x * x + y * y) - 0.6;
  return std::sqrt(q * q + z * z) - 0.25;
}

TEST(MarchingCubes, SphereIsClosedGenusZeroOutwardOnTheLevelSet) {
  const int64_t n = 40;
  const IsoSurface m = marching_cubes(sample(sphere, n), 0);
  ASSERT_GT(m.num_faces(), 1000);
  const Topology t = check_closed_manifold(m);
  EXPECT_EQ(t.euler, 2);
  const double exact = 4.0 / 3.0 * M_PI * 0.7 * 0.7 * 0.7;
  EXPECT_NEAR(t.volume, exact, 0.01 * exact);  // positive: faces wind outwards
  // Linear interpolation of |p| - r along a cell puts vertices within O(h^2 / r).
  const double h = 2.0 / double(n - 1);
  double worst = 0;
  for (int64_t v = 0; v < m.num_vertices(); ++v)
    worst = std::max(worst, std::abs(sphere(m.vertices[3 * v], m.vertices[3 * v + 1], m.vertices[3 * v + 2])));
  EXPECT_LT(worst, 0.5 * h * h / 0.7);  // measured: 0.36 h^2 / 0.7
  const MeshQuality q = mesh_quality(testing::soup(m.vertices, m.faces, "sphere"));
  EXPECT_TRUE(q.manifold() && q.closed());
  EXPECT_EQ(q.components, 1);
  EXPECT_EQ(q.self_intersections, 0);
}

TEST(MarchingCubes, TorusHasEulerCharacteristicZero) {
  const IsoSurface m = marching_cubes(sample(torus, 48), 0);
  const Topology t = check_closed_manifold(m);
  EXPECT_EQ(t.euler, 0);
  const double exact = 2 * M_PI * M_PI * 0.6 * 0.25 * 0.25;
  EXPECT_NEAR(t.volume, exact, 0.03 * exact);
  const MeshQuality q = mesh_quality(testing::soup(m.vertices, m.faces, "torus"));
  ASSERT_TRUE(q.has_genus);
  EXPECT_EQ(q.genus, 1);
}

TEST(MarchingCubes, TwoSpheresAreTwoComponents) {
  const auto two = [](double x, double y, double z) {
    return std::min(std::sqrt((x - 0.5) * (x - 0.5) + y * y + z * z), std::sqrt((x + 0.5) * (x + 0.5) + y * y + z * z)) -
           0.3;
  };
  const IsoSurface m = marching_cubes(sample(two, 33), 0);
  EXPECT_EQ(check_closed_manifold(m).euler, 4);
  EXPECT_EQ(mesh_quality(testing::soup(m.vertices, m.faces, "two")).components, 2);
}

// Every face of every cube ambiguous: inside and outside alternate like a 3-D checkerboard.
TEST(MarchingCubes, CheckerboardStaysClosedAndManifold) {
  Rng rng(3);
  for (int trial = 0; trial < 4; ++trial) {
    ScalarGrid g = sample([&](double, double, double) { return 0.2 + rng.uniform(); }, 10);
    for (int64_t z = 0; z < 10; ++z)
      for (int64_t y = 0; y < 10; ++y)
        for (int64_t x = 0; x < 10; ++x)
          if ((x + y + z) % 2) g.values[x + 10 * (y + 10 * z)] *= -1;
    close_border(g, 1);
    const IsoSurface m = marching_cubes(g, 0);
    ASSERT_GT(m.num_faces(), 0);
    const Topology t = check_closed_manifold(m);
    EXPECT_EQ(t.euler % 2, 0);
    EXPECT_GT(t.volume, 0);
  }
}

// Two inside grid points diagonal on one face, the face's other corners at +1: the
// asymptotic decider joins them across the face (one surface) exactly when the
// bilinear saddle is inside, i.e. when their product s^2 exceeds 1 * 1.
TEST(MarchingCubes, AmbiguousFaceFollowsTheBilinearSaddle) {
  for (const double s : {0.5, 0.9, 1.1, 2.0}) {
    ScalarGrid g = sample([](double, double, double) { return 1.0; }, 4);
    g.values[1 + 4 * (1 + 4 * 1)] = static_cast<float>(-s);
    g.values[2 + 4 * (2 + 4 * 1)] = static_cast<float>(-s);
    const IsoSurface m = marching_cubes(g, 0);
    const Topology t = check_closed_manifold(m);
    const MeshQuality q = mesh_quality(testing::soup(m.vertices, m.faces, "saddle"));
    EXPECT_EQ(q.components, s > 1 ? 1 : 2) << "s = " << s;
    EXPECT_EQ(t.euler, s > 1 ? 2 : 4) << "s = " << s;
  }
}

TEST(MarchingCubes, RandomGridsStayClosedAndManifold) {
  Rng rng(11);
  for (int trial = 0; trial < 30; ++trial) {
    ScalarGrid g = sample([&](double, double, double) { return rng.uniform(-1, 1); }, 9);
    close_border(g, 1);
    const IsoSurface m = marching_cubes(g, 0.1 * (trial % 3));
    const Topology t = check_closed_manifold(m);
    EXPECT_EQ(t.euler % 2, 0) << "trial " << trial;
    EXPECT_GT(t.volume, 0) << "trial " << trial;
  }
}

// Exactly the grid points that are inside are enclosed: every inside grid point
// lies in the mesh's interior by a ray parity test along +x.
TEST(MarchingCubes, RandomGridEnclosesItsInsidePoints) {
  Rng rng(5);
  ScalarGrid g = sample([&](double, double, double) { return rng.uniform(-1, 1); }, 8);
  close_border(g, 1);
  const IsoSurface m = marching_cubes(g, 0);
  // Ray from a grid point (jittered off the grid planes) along +x, counting crossed faces.
  const auto crossings = [&](double px, double py, double pz) {
    int count = 0;
    for (int64_t f = 0; f < m.num_faces(); ++f) {
      const double* a = &m.vertices[3 * m.faces[3 * f]];
      const double* b = &m.vertices[3 * m.faces[3 * f + 1]];
      const double* c = &m.vertices[3 * m.faces[3 * f + 2]];
      // Barycentric test in the (y, z) plane, then the hit's x against px.
      const double d = (b[1] - a[1]) * (c[2] - a[2]) - (c[1] - a[1]) * (b[2] - a[2]);
      if (d == 0) continue;
      const double u = ((py - a[1]) * (c[2] - a[2]) - (c[1] - a[1]) * (pz - a[2])) / d;
      const double w = ((b[1] - a[1]) * (pz - a[2]) - (py - a[1]) * (b[2] - a[2])) / d;
      if (u < 0 || w < 0 || u + w > 1) continue;
      if (a[0] + u * (b[0] - a[0]) + w * (c[0] - a[0]) > px) ++count;
    }
    return count;
  };
  const double h = g.spacing[0];
  int checked = 0;
  for (int64_t z = 1; z < 7; ++z)
    for (int64_t y = 1; y < 7; ++y)
      for (int64_t x = 1; x < 7; ++x) {
        const bool inside = g.values[x + 8 * (y + 8 * z)] < 0;
        const int c = crossings(-1 + h * x, -1 + h * y + 1e-4 * h, -1 + h * z + 2e-4 * h);
        EXPECT_EQ(c % 2 == 1, inside) << "grid point " << x << " " << y << " " << z;
        ++checked;
      }
  EXPECT_EQ(checked, 216);
}

TEST(MarchingCubes, OpenAtTheGridBorder) {
  const IsoSurface m = marching_cubes(sample([](double, double, double z) { return z - 0.3; }, 9), 0);
  const MeshQuality q = mesh_quality(testing::soup(m.vertices, m.faces, "plane"));
  EXPECT_TRUE(q.manifold());
  EXPECT_EQ(q.boundary_loops, 1);
  for (int64_t v = 0; v < m.num_vertices(); ++v) EXPECT_NEAR(m.vertices[3 * v + 2], 0.3, 1e-6);
}

TEST(MarchingCubes, SameMeshAtAnyThreadCount) {
  const ScalarGrid g = sample(torus, 30);
  const int before = num_threads();
  set_num_threads(1);
  const IsoSurface one = marching_cubes(g, 0.01);
  set_num_threads(3);
  const IsoSurface three = marching_cubes(g, 0.01);
  set_num_threads(before);
  EXPECT_EQ(one.vertices, three.vertices);
  EXPECT_EQ(one.faces, three.faces);
}

TEST(MarchingCubes, RefusesBadGrids) {
  ScalarGrid g = sample(sphere, 4);
  g.values[1 + 4 * (2 + 4 * 3)] = NAN;
  try {
    marching_cubes(g, 0);
    FAIL() << "a NaN was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("(1, 2, 3) is NaN"), std::string::npos) << e.what();
  }
  ScalarGrid flat = sample(sphere, 4);
  flat.size = {4, 16, 1};
  EXPECT_THROW(marching_cubes(flat, 0), Error);
  ScalarGrid short_values = sample(sphere, 4);
  short_values.values.pop_back();
  EXPECT_THROW(marching_cubes(short_values, 0), Error);
  EXPECT_THROW(marching_cubes(sample(sphere, 4), NAN), Error);
}

}  // namespace
}  // namespace geograd::recon
