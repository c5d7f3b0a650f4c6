// recon::mesh_quality on meshes whose answers are known: triangle shapes,
// manifoldness, boundary loops, components, genus, self-intersections.
#include "geograd/recon/mesh_quality.h"

#include <gtest/gtest.h>

#include "geograd/core/error.h"
#include "recon/test_meshes.h"

namespace {

using namespace geograd;
using namespace geograd::testing;
using recon::mesh_quality;
using recon::MeshQuality;

TEST(MeshQuality, CubeOfRightIsoscelesTrianglesHasAnglesOf45And90) {
  const MeshQuality q = mesh_quality(box(0, 1));
  EXPECT_EQ(q.vertices, 8);
  EXPECT_EQ(q.faces, 12);
  EXPECT_NEAR(q.min_angle_deg, 45, 1e-9);
  EXPECT_EQ(q.angles_30_90, 1.0);
  // 2r/R of a right isosceles triangle: r = (2 - sqrt 2) / 2, R = sqrt(2) / 2 for legs of 1.
  EXPECT_NEAR(q.radius_ratio, 2 * (2 - std::sqrt(2.0)) / 2 / (std::sqrt(2.0) / 2), 1e-12);
  EXPECT_TRUE(q.manifold());
  EXPECT_TRUE(q.closed());
  EXPECT_EQ(q.boundary_loops, 0);
  EXPECT_EQ(q.components, 1);
  ASSERT_TRUE(q.has_genus);
  EXPECT_EQ(q.genus, 0);
  EXPECT_EQ(q.self_intersections, 0);
  EXPECT_EQ(q.degenerate_faces, 0);
}

TEST(MeshQuality, EquilateralTrianglesHaveRadiusRatioOne) {
  const MeshQuality q = mesh_quality(soup({0, 0, 0, 1, 0, 0, 0.5, std::sqrt(3.0) / 2, 0}, {0, 1, 2}, "tri"));
  EXPECT_NEAR(q.radius_ratio, 1, 1e-12);
  EXPECT_NEAR(q.min_angle_deg, 60, 1e-9);
  EXPECT_EQ(q.boundary_loops, 1);
  EXPECT_EQ(q.genus, 0);
}

TEST(MeshQuality, TorusHasGenusOne) {
  const MeshQuality q = mesh_quality(torus(24, 12));
  EXPECT_TRUE(q.manifold());
  EXPECT_TRUE(q.closed());
  EXPECT_EQ(q.components, 1);
  ASSERT_TRUE(q.has_genus);
  EXPECT_EQ(q.genus, 1);
  EXPECT_EQ(q.self_intersections, 0);
}

TEST(MeshQuality, OpenGridIsADiscWithOneBoundaryLoop) {
  const MeshQuality q = mesh_quality(open_grid(5));
  EXPECT_TRUE(q.manifold());
  EXPECT_EQ(q.boundary_edges, 20);
  EXPECT_EQ(q.boundary_loops, 1);
  ASSERT_TRUE(q.has_genus);
  EXPECT_EQ(q.genus, 0);
}

TEST(MeshQuality, TwoDisjointTetrahedraAreTwoComponentsOfGenusZero) {
  const MeshQuality q = mesh_quality(concat(tetrahedron(0), tetrahedron(3)));
  EXPECT_EQ(q.components, 2);
  EXPECT_TRUE(q.manifold());
  ASSERT_TRUE(q.has_genus);
  EXPECT_EQ(q.genus, 0);  // chi = 2 each
  EXPECT_EQ(q.self_intersections, 0);
}

TEST(MeshQuality, ThreeFacesOnOneEdgeAreNotManifoldAndHaveNoGenus) {
  // Edge (0, 1) is shared by three triangles.
  const MeshQuality q = mesh_quality(soup({0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1}, {0, 1, 2, 1, 0, 3, 0, 1, 4}, "fin"));
  EXPECT_EQ(q.non_manifold_edges, 1);
  EXPECT_FALSE(q.edge_manifold());
  EXPECT_FALSE(q.manifold());
  EXPECT_FALSE(q.has_genus);
}

TEST(MeshQuality, TwoConesTouchingAtATipAreVertexNonManifold) {
  // Two tetrahedra sharing vertex 0 only.
  io::TriangleSoup m = concat(tetrahedron(0), tetrahedron(-1));
  for (int32_t& v : m.faces)
    if (v == 5) v = 0;  // the second tetrahedron's (0, 0, 0) corner is vertex 5: (-1+1, 0, 0)
  const MeshQuality q = mesh_quality(m);
  EXPECT_TRUE(q.edge_manifold());
  EXPECT_EQ(q.non_manifold_vertices, 1);
  EXPECT_FALSE(q.manifold());
  EXPECT_FALSE(q.has_genus);
  EXPECT_EQ(q.components, 1);
}

TEST(MeshQuality, TwoOverlappingBoxesSelfIntersect) {
  const MeshQuality q = mesh_quality(concat(box(0, 1), box(0.5, 1.5)));
  EXPECT_GT(q.self_intersections, 0);
  EXPECT_EQ(q.components, 2);
  EXPECT_TRUE(q.manifold());
  // Apart, they do not.
  EXPECT_EQ(mesh_quality(concat(box(0, 1), box(2, 3))).self_intersections, 0);
}

TEST(MeshQuality, DegenerateFacesAreCountedNotFatal) {
  // A cube plus a collinear sliver and a face with a repeated corner.
  io::TriangleSoup m = box(0, 1);
  m.vertices.insert(m.vertices.end(), {0.5, 0, 0});  // vertex 8, on edge (0, 1)
  m.faces.insert(m.faces.end(), {0, 8, 1, 2, 2, 3});
  const MeshQuality q = mesh_quality(m);
  EXPECT_EQ(q.degenerate_faces, 2);
  EXPECT_EQ(q.faces, 14);
  EXPECT_NEAR(q.min_angle_deg, 45, 1e-9);  // the degenerate faces have no angles
  EXPECT_EQ(q.angles_30_90, 1.0);
}

TEST(MeshQuality, BadIndicesAndNonFiniteVerticesAreErrors) {
  EXPECT_THROW(mesh_quality(soup({0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 3}, "bad")), Error);
  EXPECT_THROW(mesh_quality(soup({0, 0, 0, 1, NAN, 0, 0, 1, 0}, {0, 1, 2}, "nan")), Error);
}

}  // namespace
