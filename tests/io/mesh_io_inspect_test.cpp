// inspect_mesh: the counts `geograd info` prints, on hand-made and real meshes.
#include <fstream>

#include "geograd/io/mesh_io.h"
#include "mesh/mesh_fixtures.h"

namespace geograd::io {
namespace {

using geograd::testing::mesh_fixture;
using geograd::testing::shared_dataset;

struct Expected {
  const char* file;
  int64_t vertices, faces, polygons, edges, boundary, non_manifold, components, isolated, degenerate;
};

TEST(MeshIoInspect, HandMadeFixtures) {
  const Expected cases[] = {
      {"tetrahedron.obj", 4, 4, 0, 6, 0, 0, 1, 0, 0},
      {"strip.obj", 5, 3, 0, 7, 5, 0, 1, 0, 0},
      {"nonmanifold_edge.obj", 5, 3, 0, 7, 6, 1, 1, 0, 0},
      {"isolated_vertex.obj", 5, 4, 0, 6, 0, 0, 1, 1, 0},
      // (0,1) has 3 faces, (0,2) 4 (face 5 repeats a corner and runs 0-2 twice).
      {"degenerate_face.obj", 5, 6, 0, 8, 2, 2, 1, 0, 2},
      {"cube_quads.off", 8, 6, 6, 12, 0, 0, 1, 0, 0},
      {"quad.obj", 6, 3, 1, 8, 6, 0, 1, 0, 0},
  };
  for (const Expected& x : cases) {
    SCOPED_TRACE(x.file);
    const MeshStats s = inspect_mesh(mesh_fixture(x.file));
    EXPECT_EQ(s.vertices, x.vertices);
    EXPECT_EQ(s.faces, x.faces);
    EXPECT_EQ(s.polygon_faces, x.polygons);
    EXPECT_EQ(s.edges, x.edges);
    EXPECT_EQ(s.boundary_edges, x.boundary);
    EXPECT_EQ(s.non_manifold_edges, x.non_manifold);
    EXPECT_EQ(s.components, x.components);
    EXPECT_EQ(s.isolated_vertices, x.isolated);
    EXPECT_EQ(s.degenerate_faces, x.degenerate);
  }
  const MeshStats tet = inspect_mesh(mesh_fixture("tetrahedron.obj"));
  EXPECT_TRUE(tet.closed_manifold());
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(tet.bbox_min[k], 0.0);
    EXPECT_EQ(tet.bbox_max[k], 1.0);
  }
  EXPECT_FALSE(inspect_mesh(mesh_fixture("strip.obj")).closed_manifold());
}

TEST(MeshIoInspect, ComponentsCountSeparatePieces) {
  const std::string path = std::string(GEOGRAD_BINARY_DIR) + "/test_tmp/mesh_io/two_pieces.obj";
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  {
    std::ofstream out(path);
    out << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 5 0 0\nv 6 0 0\nv 5 1 0\nv 9 9 9\nf 1 2 3\nf 4 5 6\n";
  }
  const MeshStats s = inspect_mesh(path);
  EXPECT_EQ(s.components, 2);
  EXPECT_EQ(s.isolated_vertices, 1);
  EXPECT_EQ(s.bbox_max[0], 9.0);
}

TEST(MeshIoInspect, SharedMeshesHaveTheirKnownTopology) {
  const std::string igl = shared_dataset("libigl-tutorial-data");
  if (igl.empty()) GTEST_SKIP() << "shared data not found under " << GEOGRAD_SHARED_DATA;
  // SOURCES.md: 3holes is a closed genus-3 triangle mesh (Euler characteristic -4).
  const MeshStats holes = inspect_mesh(igl + "/3holes.off");
  EXPECT_TRUE(holes.closed_manifold());
  EXPECT_EQ(holes.components, 1);
  EXPECT_EQ(holes.vertices - holes.edges + holes.faces, -4);
  // The STL box: 8 welded corners, 12 triangles, closed.
  const std::string gc = shared_dataset("geometry-central/test/assets");
  if (!gc.empty()) {
    const MeshStats box = inspect_mesh(gc + "/stl_box_binary.stl");
    EXPECT_EQ(box.vertices, 8);
    EXPECT_EQ(box.edges, 18);
    EXPECT_TRUE(box.closed_manifold());
    EXPECT_EQ(box.bbox_max[0] - box.bbox_min[0], 10.0);
  }
  // halftunnel: quads with a boundary.
  const MeshStats tunnel = inspect_mesh(igl + "/halftunnel.off");
  EXPECT_GT(tunnel.boundary_edges, 0);
  EXPECT_GT(tunnel.polygon_faces, 0);
  EXPECT_EQ(tunnel.non_manifold_edges, 0);
}

}  // namespace
}  // namespace geograd::io
