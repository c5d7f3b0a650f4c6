// Broken mesh files: each gives an IoError naming the file and the problem.
#include <fstream>
#include <iterator>

#include "geograd/io/mesh_io.h"
#include "mesh/mesh_fixtures.h"

namespace geograd::io {
namespace {

using geograd::testing::expect_error;
using geograd::testing::mesh_fixture;

void expect_read_error(const std::string& name, std::vector<std::string> parts) {
  parts.insert(parts.begin(), name);  // the message names the file
  expect_error<IoError>([&] { read_mesh(mesh_fixture(name)); }, parts);
}

TEST(MeshIoErrors, MissingEmptyAndUnknownFiles) {
  expect_read_error("does_not_exist.obj", {"no such file"});
  expect_read_error("empty.obj", {"is empty"});
  expect_read_error("wrong_extension.xyz", {"unknown mesh format '.xyz'"});
  expect_error<IoError>([] { read_mesh(std::string(GEOGRAD_TEST_DATA) + "/mesh.obj"); }, {"no such file"});
}

TEST(MeshIoErrors, TruncatedFilesSaySo) {
  expect_read_error("truncated.obj", {"line 7", "face has 2 corners", "truncated"});
  expect_read_error("truncated_vertex.obj", {"line 9", "vertex has 2 coordinates", "truncated"});
  expect_read_error("truncated.off", {"truncated", "declares 4 faces", "after 2"});
  expect_read_error("truncated.ply", {"truncated", "element 'face' row 2 of 4"});
  expect_read_error("truncated.stl", {"truncated", "inside facet 2"});
}

TEST(MeshIoErrors, BadCoordinatesAndIndices) {
  expect_read_error("nan_vertex.obj", {"line 3", "vertex 2", "NaN or infinite"});
  expect_read_error("inf_vertex.off", {"line 6", "vertex 3", "NaN or infinite"});
  expect_read_error("index_out_of_range.obj", {"line 7", "vertex index 5 is out of range", "4 vertices"});
  expect_read_error("zero_index.obj", {"line 4", "index 0 is invalid"});
  expect_read_error("two_corner_face.obj", {"line 4", "face has 2 corners"});
  expect_read_error("no_faces.obj", {"has no faces"});
  expect_read_error("garbage.off", {"expected an OFF header", "'not'"});
}

TEST(MeshIoErrors, OffAndPlyIndexChecks) {
  const std::string dir = std::string(GEOGRAD_BINARY_DIR) + "/test_tmp/mesh_io";
  std::filesystem::create_directories(dir);
  {
    std::ofstream(dir + "/bad_index.off") << "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n";
    std::ofstream(dir + "/bad_index.ply") << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                                             "property float y\nproperty float z\nelement face 1\n"
                                             "property list uchar int vertex_indices\nend_header\n"
                                             "0 0 0\n1 0 0\n0 1 0\n3 0 1 -1\n";
    std::ofstream(dir + "/negative_face.off") << "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 -2\n";
  }
  expect_error<IoError>([&] { read_mesh(dir + "/bad_index.off"); }, {"bad_index.off", "line 6", "vertex index 3"});
  expect_error<IoError>([&] { read_mesh(dir + "/bad_index.ply"); }, {"bad_index.ply", "face 0", "not a vertex index"});
  expect_error<IoError>([&] { read_mesh(dir + "/negative_face.off"); }, {"vertex index -2 is out of range"});
}

TEST(MeshIoErrors, ObjNegativeIndexBeforeTheFirstVertex) {
  const std::string path = std::string(GEOGRAD_BINARY_DIR) + "/test_tmp/mesh_io/neg.obj";
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  std::ofstream(path) << "v 0 0 0\nv 1 0 0\nf -1 -2 -3\nv 0 1 0\n";
  expect_error<IoError>([&] { read_mesh(path); }, {"neg.obj", "line 3", "index -3 points before the first vertex"});
}

// Every prefix of a valid file, and copies with one byte changed, either read or
// fail with an IoError: never a crash, a hang or another exception type.
TEST(MeshIoErrors, DamagedCopiesOfValidFilesNeverCrash) {
  const std::string dir = std::string(GEOGRAD_BINARY_DIR) + "/test_tmp/mesh_io/damaged";
  std::filesystem::create_directories(dir);
  const char* const junk[] = {"9", "-", "\n", " ", "x", "\xff", "\0"};
  int64_t read_ok = 0, refused = 0;
  for (const char* name : {"tetrahedron.obj", "tetrahedron.off", "tetrahedron.ply", "tetrahedron.stl"}) {
    std::ifstream in(mesh_fixture(name), std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string ext = std::filesystem::path(name).extension().string();
    // About 100 variants per file keep this to a second or two (each is a file write).
    std::vector<std::string> variants;
    for (size_t n = 0; n < bytes.size(); n += 1 + bytes.size() / 60) variants.push_back(bytes.substr(0, n));
    for (size_t i = 0; i < bytes.size(); i += 1 + bytes.size() / 6) {
      for (const char* j : junk) variants.push_back(bytes.substr(0, i) + std::string(j, 1) + bytes.substr(i + 1));
    }
    for (size_t v = 0; v < variants.size(); ++v) {
      const std::string path = dir + "/v" + ext;
      std::ofstream(path, std::ios::binary) << variants[v];
      try {
        const TriangleSoup s = read_mesh(path);
        ++read_ok;
        for (int32_t i : s.faces) ASSERT_LT(i, s.num_vertices()) << name << " variant " << v;
      } catch (const IoError&) {
        ++refused;
      }
    }
  }
  EXPECT_GT(read_ok, 0);
  EXPECT_GT(refused, 0);
}

}  // namespace
}  // namespace geograd::io
