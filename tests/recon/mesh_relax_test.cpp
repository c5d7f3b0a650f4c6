// recon::relax_mesh: better angles, the mesh kept manifold, closed and on its
// surface, boundaries and features kept, collapses down to the vertex floor.
#include "geograd/recon/mesh_relax.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "geograd/core/error.h"
#include "geograd/recon/mesh_quality.h"
#include "recon/test_meshes.h"

namespace {

using namespace geograd;
using namespace geograd::testing;

int64_t used_vertices(const std::vector<int32_t>& faces, size_t V) {
  std::vector<char> used(V, 0);
  for (int32_t v : faces) used[v] = 1;
  return std::count(used.begin(), used.end(), 1);
}

// A 10 x 10 grid of right isosceles triangles with its interior vertices pushed
// about in the plane (up to 0.4 of a cell): slivers and obtuse triangles, which
// the pass flips and relaxes back towards good shapes, in the plane, with the
// boundary where it was.
TEST(MeshRelax, JitteredFlatGridGetsBetterAnglesAndStaysFlat) {
  const int n = 10;
  io::TriangleSoup grid = open_grid(n);
  for (int j = 1; j < n; ++j)
    for (int i = 1; i < n; ++i) {
      const int v = j * (n + 1) + i;
      grid.vertices[3 * v] += 0.4 / n * std::sin(12.9898 * v);
      grid.vertices[3 * v + 1] += 0.4 / n * std::cos(78.233 * v);
    }
  const recon::MeshQuality before = recon::mesh_quality(grid);
  std::vector<double> x = grid.vertices;
  std::vector<int32_t> f = grid.faces;
  recon::MeshRelaxOptions keep;
  keep.keep_directions = true;  // collapses only, and there is no target edge: nothing changes
  const recon::MeshRelaxStats kept = recon::relax_mesh(x, f, open_grid(1), keep);
  EXPECT_EQ(kept.flips + kept.moves + kept.collapses, 0);
  EXPECT_EQ(x, grid.vertices);
  EXPECT_EQ(f, grid.faces);
  const recon::MeshRelaxStats stats = recon::relax_mesh(x, f, open_grid(1));
  const recon::MeshQuality after = recon::mesh_quality(soup(x, f, "relaxed"));
  EXPECT_GT(stats.flips, 0);
  EXPECT_GT(stats.moves, 0);
  EXPECT_EQ(stats.collapses, 0);  // no target edge given
  EXPECT_LT(before.angles_30_90, 0.85);
  EXPECT_GT(after.angles_30_90, 0.97);
  EXPECT_GT(after.min_angle_deg, before.min_angle_deg + 10);
  EXPECT_TRUE(after.manifold());
  EXPECT_EQ(after.boundary_loops, 1);
  EXPECT_EQ(after.faces, before.faces);
  for (size_t v = 0; v < x.size() / 3; ++v) {
    EXPECT_EQ(x[3 * v + 2], 0.0);
    const bool on_boundary = grid.vertices[3 * v] == 0 || grid.vertices[3 * v] == 1 || grid.vertices[3 * v + 1] == 0 ||
                             grid.vertices[3 * v + 1] == 1;
    if (on_boundary) {
      EXPECT_TRUE(x[3 * v] == grid.vertices[3 * v] && x[3 * v + 1] == grid.vertices[3 * v + 1]) << v;
    }
  }
}

// An icosphere (642 vertices, edges about 0.16) with a target edge of 0.3: every
// edge is short, and collapses stop at the floor of 550 vertices; the result is
// still a closed manifold sphere with its vertices on the input's faces.
TEST(MeshRelax, CollapsesShortEdgesDownToTheVertexFloor) {
  const io::TriangleSoup sphere = icosphere(3);
  std::vector<double> x = sphere.vertices;
  std::vector<int32_t> f = sphere.faces;
  recon::MeshRelaxOptions o;
  o.target_edge = 0.3;
  o.min_vertices = 550;
  const recon::MeshRelaxStats stats = recon::relax_mesh(x, f, sphere, o);
  const int64_t V = used_vertices(f, x.size() / 3);
  EXPECT_EQ(stats.collapses, 642 - V);
  EXPECT_GE(V, 550);
  EXPECT_LT(V, 600);
  const recon::MeshQuality q = recon::mesh_quality(soup(x, f, "collapsed"));
  EXPECT_TRUE(q.manifold());
  EXPECT_TRUE(q.closed());
  EXPECT_EQ(q.faces, 2 * V - 4);  // Euler: a closed sphere
  EXPECT_EQ(q.self_intersections, 0);
  for (size_t v = 0; v < x.size() / 3; ++v) {
    const double r = std::hypot(x[3 * v], x[3 * v + 1], x[3 * v + 2]);
    EXPECT_TRUE(r > 0.98 && r < 1 + 1e-9) << v << ": " << r;  // on a face of the icosphere
  }
}

// Collapses on a flat grid of cells of 0.1 x 0.05 (target edge 0.1):
// an edge with one end on the boundary collapses onto that end, so the rectangle
// keeps its corners, its area and its one boundary loop, and all stays in its plane.
TEST(MeshRelax, CollapsesKeepTheBoundaryWhereItIs) {
  const int n = 10;
  auto flattened = [](io::TriangleSoup m) {
    for (size_t v = 0; v < m.vertices.size() / 3; ++v) m.vertices[3 * v + 1] *= 0.5;
    return m;
  };
  const io::TriangleSoup grid = flattened(open_grid(n));
  std::vector<double> x = grid.vertices;
  std::vector<int32_t> f = grid.faces;
  recon::MeshRelaxOptions o;
  o.target_edge = 0.1;
  const recon::MeshRelaxStats stats = recon::relax_mesh(x, f, flattened(open_grid(1)), o);
  EXPECT_GT(stats.collapses, 5);
  const recon::MeshQuality q = recon::mesh_quality(soup(x, f, "collapsed"));
  EXPECT_TRUE(q.manifold());
  EXPECT_EQ(q.boundary_loops, 1);
  double area = 0;
  std::vector<char> used(x.size() / 3, 0);
  for (size_t t = 0; t < f.size(); t += 3) {
    const double* a = &x[3 * f[t]];
    const double* b = &x[3 * f[t + 1]];
    const double* c = &x[3 * f[t + 2]];
    area += 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
    used[f[t]] = used[f[t + 1]] = used[f[t + 2]] = 1;
  }
  EXPECT_NEAR(area, 0.5, 1e-12);
  for (int corner : {0, n, n * (n + 1), (n + 1) * (n + 1) - 1}) {
    EXPECT_TRUE(used[corner]) << corner;
    EXPECT_EQ(x[3 * corner], grid.vertices[3 * corner]);
    EXPECT_EQ(x[3 * corner + 1], grid.vertices[3 * corner + 1]);
  }
  for (size_t v = 0; v < x.size() / 3; ++v) EXPECT_EQ(x[3 * v + 2], 0.0);
}

// A cube's vertices all lie on feature edges (faces at 90 degrees): nothing moves
// and no edge flips across a crease.
TEST(MeshRelax, FeaturesStayPut) {
  const io::TriangleSoup cube = box(0, 1);
  std::vector<double> x = cube.vertices;
  std::vector<int32_t> f = cube.faces;
  const recon::MeshRelaxStats stats = recon::relax_mesh(x, f, cube);
  EXPECT_EQ(stats.moves, 0);
  EXPECT_EQ(x, cube.vertices);
  EXPECT_TRUE(recon::mesh_quality(soup(x, f, "cube")).closed());
}

TEST(MeshRelax, BadMeshesAreErrors) {
  std::vector<double> x = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  std::vector<int32_t> f = {0, 1, 3};
  EXPECT_THROW(recon::relax_mesh(x, f, open_grid(1)), Error);
  std::vector<int32_t> pair = {0, 1};
  EXPECT_THROW(recon::relax_mesh(x, pair, open_grid(1)), Error);
}

}  // namespace
