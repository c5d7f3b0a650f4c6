// The mesh readers: every format gives the same arrays, in file order.
#include <algorithm>
#include <cstring>
#include <fstream>

#include "geograd/io/mesh_io.h"
#include "mesh/mesh_fixtures.h"

namespace geograd::io {
namespace {

using geograd::testing::mesh_fixture;
using geograd::testing::shared_dataset;

const std::vector<double> kTetVertices = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
const std::vector<int32_t> kTetFaces = {0, 1, 2, 0, 3, 1, 1, 3, 2, 0, 2, 3};

std::string temp_path(const std::string& name) {
  const auto dir = std::filesystem::path(GEOGRAD_BINARY_DIR) / "test_tmp" / "mesh_io";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

void expect_tetrahedron(const TriangleSoup& s) {
  EXPECT_EQ(s.vertices, kTetVertices) << s.source;
  EXPECT_EQ(s.faces, kTetFaces) << s.source;
  EXPECT_TRUE(s.warnings.empty()) << s.source;
}

TEST(MeshIoRead, EveryFormatReadsTheTetrahedronInFileOrder) {
  for (const char* name : {"tetrahedron.obj", "tetrahedron_syntax.obj", "tetrahedron.off",
                           "tetrahedron_header_counts.off", "tetrahedron.ply", "tetrahedron.stl"}) {
    expect_tetrahedron(read_mesh(mesh_fixture(name)));
  }
}

TEST(MeshIoRead, KnownExtensions) {
  for (const char* p : {"a.obj", "b.OFF", "dir.x/c.Ply", "d.stl"}) EXPECT_TRUE(is_mesh_file(p)) << p;
  for (const char* p : {"a.xyz", "obj", "a.obj.gz", "a."}) EXPECT_FALSE(is_mesh_file(p)) << p;
}

TEST(MeshIoRead, LowerExtension) {
  EXPECT_EQ(lower_extension("dir.X/a.OBJ"), ".obj");
  EXPECT_EQ(lower_extension("a.tar.XZ"), ".xz");
  EXPECT_EQ(lower_extension("dir.x/noext"), "");
  EXPECT_EQ(lower_extension(".hidden"), "");
}

TEST(MeshIoRead, ExtensionIsCaseInsensitive) {
  const std::string path = temp_path("TET.OBJ");
  std::filesystem::copy_file(mesh_fixture("tetrahedron.obj"), path, std::filesystem::copy_options::overwrite_existing);
  expect_tetrahedron(read_mesh(path));
}

// Writes the tetrahedron as binary PLY with float32 coordinates and int32 indices.
void write_binary_ply(const std::string& path, bool big_endian) {
  std::ofstream out(path, std::ios::binary);
  out << "ply\nformat " << (big_endian ? "binary_big_endian" : "binary_little_endian")
      << " 1.0\nelement vertex 4\nproperty double nx\nproperty float x\nproperty float y\nproperty float z\n"
         "element face 4\nproperty list uchar int vertex_indices\nend_header\n";
  auto put = [&](const void* p, size_t n) {
    char b[8];
    std::memcpy(b, p, n);
    if (big_endian) std::reverse(b, b + n);
    out.write(b, static_cast<std::streamsize>(n));
  };
  for (int v = 0; v < 4; ++v) {
    const double junk = 42.0;
    put(&junk, 8);
    for (int k = 0; k < 3; ++k) {
      const float x = static_cast<float>(kTetVertices[3 * v + k]);
      put(&x, 4);
    }
  }
  for (int f = 0; f < 4; ++f) {
    const uint8_t three = 3;
    put(&three, 1);
    for (int k = 0; k < 3; ++k) put(&kTetFaces[3 * f + k], 4);
  }
}

TEST(MeshIoRead, BinaryPlyBothByteOrders) {
  for (bool big : {false, true}) {
    const std::string path = temp_path(big ? "tet_be.ply" : "tet_le.ply");
    write_binary_ply(path, big);
    expect_tetrahedron(read_mesh(path));
  }
}

TEST(MeshIoRead, BinaryStlWeldsCornersByFirstAppearance) {
  const TriangleSoup ascii = read_mesh(mesh_fixture("tetrahedron.stl"));
  const std::string path = temp_path("tet_binary.stl");
  {
    std::ofstream out(path, std::ios::binary);
    char header[80] = "solid looking header of a binary file";
    out.write(header, 80);
    const uint32_t n = 4;
    out.write(reinterpret_cast<const char*>(&n), 4);
    for (int f = 0; f < 4; ++f) {
      float rec[12] = {0, 0, 0};
      for (int c = 0; c < 3; ++c) {
        for (int k = 0; k < 3; ++k) rec[3 + 3 * c + k] = static_cast<float>(kTetVertices[3 * kTetFaces[3 * f + c] + k]);
      }
      out.write(reinterpret_cast<const char*>(rec), sizeof rec);
      const uint16_t attr = 0;
      out.write(reinterpret_cast<const char*>(&attr), 2);
    }
  }
  const TriangleSoup binary = read_mesh(path);
  EXPECT_EQ(binary.vertices, ascii.vertices);
  EXPECT_EQ(binary.faces, ascii.faces);
  expect_tetrahedron(binary);
}

TEST(MeshIoRead, PolygonsAreRefusedOrFanTriangulatedWithAWarning) {
  geograd::testing::expect_error<IoError>([] { read_mesh(mesh_fixture("quad.obj")); },
                                          {"quad.obj", "face 2 has 4 corners", "triangles"});
  MeshReadOptions fan;
  fan.polygons = PolygonPolicy::FanTriangulate;
  const TriangleSoup s = read_mesh(mesh_fixture("quad.obj"), fan);
  EXPECT_EQ(s.faces, (std::vector<int32_t>{0, 1, 2, 0, 2, 3, 1, 4, 5, 1, 5, 2}));
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_NE(s.warnings[0].find("1 faces with more than 3 corners"), std::string::npos) << s.warnings[0];

  const PolygonSoup cube = read_polygons(mesh_fixture("cube_quads.off"));
  EXPECT_EQ(cube.num_faces(), 6);
  EXPECT_EQ(cube.corners(0), 4);
  EXPECT_EQ(triangulate(cube, PolygonPolicy::FanTriangulate).num_faces(), 12);
}

TEST(MeshIoRead, SharedAssetsInEveryFormat) {
  const std::string gc = shared_dataset("geometry-central/test/assets");
  const std::string igl = shared_dataset("libigl-tutorial-data");
  if (gc.empty() || igl.empty()) GTEST_SKIP() << "shared data not found under " << GEOGRAD_SHARED_DATA;
  // Binary little-endian PLY (VCGLIB): counts from its header.
  const TriangleSoup bob = read_mesh(gc + "/bob_small.ply");
  EXPECT_EQ(bob.num_vertices(), 250);
  EXPECT_EQ(bob.num_faces(), 500);
  // The same box as ascii and as binary STL: same welded arrays.
  const TriangleSoup a = read_mesh(gc + "/stl_box_ascii.stl"), b = read_mesh(gc + "/stl_box_binary.stl");
  EXPECT_EQ(a.num_faces(), 12);
  EXPECT_EQ(a.num_vertices(), 8);
  EXPECT_EQ(a.faces, b.faces);
  EXPECT_EQ(a.vertices, b.vertices);
  // OFF with a header of counts and exact values.
  const TriangleSoup two = read_mesh(igl + "/2triangles.off");
  EXPECT_EQ(two.vertices, (std::vector<double>{0, 0, 0, 1, 0, 0, 1, 1, 1, 2, 1, 0}));
  EXPECT_EQ(two.faces, (std::vector<int32_t>{0, 1, 2, 1, 3, 2}));
  // Pentagons.
  const PolygonSoup dodeca = read_polygons(gc + "/dodecahedron_poly.obj");
  EXPECT_EQ(dodeca.num_faces(), 12);
  for (int64_t f = 0; f < 12; ++f) EXPECT_EQ(dodeca.corners(f), 5);
}

TEST(MeshIoRead, MeshcnnDatasetObjMatchesItsHeaderCounts) {
  const std::string human = shared_dataset("human_seg");
  if (human.empty()) GTEST_SKIP() << "shared data not found under " << GEOGRAD_SHARED_DATA;
  // Meshlab writes "# Vertices: 752" and "# Faces: 1500" into these files.
  const TriangleSoup s = read_mesh(human + "/train/MIT_animation__meshes_bouncing__meshes__mesh_0000.obj");
  EXPECT_EQ(s.num_vertices(), 752);
  EXPECT_EQ(s.num_faces(), 1500);
  EXPECT_DOUBLE_EQ(s.vertices[0], -0.001890);
  EXPECT_DOUBLE_EQ(s.vertices[1], 0.039511);
  EXPECT_DOUBLE_EQ(s.vertices[2], -0.378943);
}

}  // namespace
}  // namespace geograd::io
