// MeshCNN's edge table on hand-derived meshes: edge ids, gemm, sides, edge
// points, edge areas, and the face filter.
#include <cmath>

#include "geograd/io/mesh_io.h"
#include "geograd/mesh/edge_table.h"
#include "mesh/mesh_fixtures.h"

namespace geograd::mesh {
namespace {

using geograd::testing::expect_error;
using geograd::testing::mesh_fixture;

EdgeMesh load(const std::string& name) {
  io::TriangleSoup s = io::read_mesh(mesh_fixture(name));
  FaceFilter kept = remove_non_manifolds(s.vertices, s.faces);
  return build_edge_mesh(s.source, std::move(s.vertices), std::move(kept.faces));
}

void expect_sides_invariant(const EdgeMesh& m) {
  for (int64_t e = 0; e < m.num_edges(); ++e) {
    for (int k = 0; k < 4; ++k) {
      const int32_t nb = m.gemm[4 * e + k];
      if (nb < 0) {
        EXPECT_EQ(m.sides[4 * e + k], -1) << "edge " << e << " slot " << k;
        continue;
      }
      ASSERT_GE(m.sides[4 * e + k], 0);
      EXPECT_EQ(m.gemm[4 * nb + m.sides[4 * e + k]], e) << "edge " << e << " slot " << k;
    }
  }
}

// Faces (0,1,2) (0,3,1) (1,3,2) (0,2,3); derivation in the comments.
TEST(EdgeTable, TetrahedronByHand) {
  const EdgeMesh m = load("tetrahedron.obj");
  // Face 0 gives e0 = 01, e1 = 12, e2 = 02; face 1 gives e3 = 03, e4 = 13.
  EXPECT_EQ(m.edges, (std::vector<int32_t>{0, 1, 1, 2, 0, 2, 0, 3, 1, 3, 2, 3}));
  // Slots 0-1: next and next-next edge of the first face, 2-3 of the second.
  EXPECT_EQ(m.gemm, (std::vector<int32_t>{1, 2, 3, 4,  //
                                          2, 0, 4, 5,  //
                                          0, 1, 5, 3,  //
                                          4, 0, 2, 5,  //
                                          0, 3, 5, 1,  //
                                          1, 4, 3, 2}));
  EXPECT_EQ(m.sides, (std::vector<int32_t>{1, 0, 1, 0,  //
                                           1, 0, 3, 0,  //
                                           1, 0, 3, 2,  //
                                           1, 2, 3, 2,  //
                                           3, 0, 1, 2,  //
                                           3, 2, 3, 2}));
  expect_sides_invariant(m);
  // v0 = the endpoint shared with gemm[e][0], v2/v3 = the apexes of faces 1/2.
  EXPECT_EQ(edge_points(m), (std::vector<int32_t>{1, 0, 2, 3,  //
                                                  2, 1, 0, 3,  //
                                                  0, 2, 1, 3,  //
                                                  3, 0, 1, 2,  //
                                                  1, 3, 0, 2,  //
                                                  2, 3, 1, 0}));
  // Three faces of area 1/2 and one of sqrt(3)/2; each edge gets a third of its two faces.
  const double big = std::sqrt(3.0) / 2, total = 1.5 + big;
  const double small_small = (0.5 / 3 + 0.5 / 3) / total, small_big = (0.5 / 3 + big / 3) / total;
  ASSERT_EQ(m.edge_areas.size(), 6u);
  double sum = 0;
  for (double a : m.edge_areas) sum += a;
  EXPECT_NEAR(sum, 1.0, 1e-15);
  EXPECT_NEAR(m.edge_areas[0], small_small, 1e-15);  // 01: faces 0 and 1
  EXPECT_NEAR(m.edge_areas[1], small_big, 1e-15);    // 12: faces 0 and 2 (2 is the slanted one)
  EXPECT_NEAR(m.edge_areas[2], small_small, 1e-15);  // 02: faces 0 and 3
  EXPECT_NEAR(m.edge_areas[3], small_small, 1e-15);  // 03: faces 1 and 3
  EXPECT_NEAR(m.edge_areas[4], small_big, 1e-15);    // 13: faces 1 and 2
  EXPECT_NEAR(m.edge_areas[5], small_big, 1e-15);    // 23: faces 2 and 3
}

// Faces (0,1,2) (2,1,3) (2,3,4): two interior edges, five on the boundary.
TEST(EdgeTable, OpenStripByHand) {
  const EdgeMesh m = load("strip.obj");
  EXPECT_EQ(m.edges, (std::vector<int32_t>{0, 1, 1, 2, 0, 2, 1, 3, 2, 3, 3, 4, 2, 4}));
  EXPECT_EQ(m.gemm, (std::vector<int32_t>{1, 2, -1, -1,  //
                                          2, 0, 3, 4,    //
                                          0, 1, -1, -1,  //
                                          4, 1, -1, -1,  //
                                          1, 3, 5, 6,    //
                                          6, 4, -1, -1,  //
                                          4, 5, -1, -1}));
  EXPECT_EQ(m.sides, (std::vector<int32_t>{1, 0, -1, -1,  //
                                           1, 0, 1, 0,    //
                                           1, 0, -1, -1,  //
                                           1, 2, -1, -1,  //
                                           3, 0, 1, 0,    //
                                           1, 2, -1, -1,  //
                                           3, 0, -1, -1}));
  expect_sides_invariant(m);
  // At the boundary the missing apex repeats the existing one.
  EXPECT_EQ(edge_points(m), (std::vector<int32_t>{1, 0, 2, 2,  //
                                                  2, 1, 0, 3,  //
                                                  0, 2, 1, 1,  //
                                                  3, 1, 2, 2,  //
                                                  2, 3, 1, 4,  //
                                                  4, 3, 2, 2,  //
                                                  2, 4, 3, 3}));
  // Three equal faces: an interior edge carries 2/9 of the area, a boundary edge 1/9.
  for (int e : {1, 4}) EXPECT_NEAR(m.edge_areas[e], 2.0 / 9, 1e-15);
  for (int e : {0, 2, 3, 5, 6}) EXPECT_NEAR(m.edge_areas[e], 1.0 / 9, 1e-15);
}

TEST(EdgeTable, VertexEdgesAreTheReferenceVeLists) {
  const EdgeMesh m = load("tetrahedron.obj");
  const VertexEdges ve = vertex_edges(m);
  EXPECT_EQ(ve.offsets, (std::vector<int32_t>{0, 3, 6, 9, 12}));
  EXPECT_EQ(ve.edges, (std::vector<int32_t>{0, 2, 3, 0, 1, 4, 1, 2, 5, 3, 4, 5}));
}

TEST(EdgeTable, FilterDropsZeroAreaAndReusedHalfEdgeFaces) {
  io::TriangleSoup s = io::read_mesh(mesh_fixture("degenerate_face.obj"));
  FaceFilter f = remove_non_manifolds(s.vertices, s.faces);
  EXPECT_EQ(f.dropped_zero_area, (std::vector<int64_t>{4, 5}));
  EXPECT_TRUE(f.dropped_reused_half_edge.empty());
  EXPECT_EQ(f.faces, std::vector<int32_t>(s.faces.begin(), s.faces.begin() + 12));

  // Face 1 runs 0->1 like face 0: an orientation flip, not a third face.
  s = io::read_mesh(mesh_fixture("flipped_face.obj"));
  f = remove_non_manifolds(s.vertices, s.faces);
  ASSERT_EQ(f.dropped_reused_half_edge.size(), 1u);
  EXPECT_EQ(f.dropped_reused_half_edge[0].face, 1);
  EXPECT_EQ(f.dropped_reused_half_edge[0].from, 0);
  EXPECT_EQ(f.dropped_reused_half_edge[0].to, 1);
  EXPECT_FALSE(f.dropped_reused_half_edge[0].third_face);
  EXPECT_EQ(f.faces.size(), 9u);

  // The third fin on an edge always repeats one of its two directions.
  s = io::read_mesh(mesh_fixture("nonmanifold_edge.obj"));
  f = remove_non_manifolds(s.vertices, s.faces);
  ASSERT_EQ(f.dropped_reused_half_edge.size(), 1u);
  EXPECT_EQ(f.dropped_reused_half_edge[0].face, 2);
  EXPECT_TRUE(f.dropped_reused_half_edge[0].third_face);
}

TEST(EdgeTable, ThirdFaceOnAnEdgeIsAnErrorNamingTheEdge) {
  io::TriangleSoup s = io::read_mesh(mesh_fixture("nonmanifold_edge.obj"));
  // Unfiltered faces: the reference's build_gemm would overflow its 4 slots here.
  expect_error<Error>([&] { build_edge_mesh(s.source, s.vertices, s.faces); },
                      {"nonmanifold_edge.obj", "vertices 0 and 1", "more than two faces", "face 2"});
}

}  // namespace
}  // namespace geograd::mesh
