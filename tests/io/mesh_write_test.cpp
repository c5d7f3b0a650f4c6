// io::write_obj and the uncoloured io::write_colored_ply read back by our own
// readers into the same mesh.
#include <gtest/gtest.h>

#include "geograd/core/error.h"
#include "geograd/io/mesh_io.h"
#include "geograd/io/mesh_write.h"
#include "io/io_test_util.h"

namespace {

using namespace geograd;
using geograd::testing::ScratchDir;
using geograd::testing::read_bytes;

const std::vector<double> kVertices = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0.1, 0.2, 1.5};
const std::vector<int32_t> kFaces = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};

TEST(MeshWrite, ObjReadsBackExactly) {
  ScratchDir dir;
  const std::string path = dir.file("t.obj");
  io::write_obj(path, kVertices, kFaces);
  const io::TriangleSoup m = io::read_mesh(path);
  EXPECT_EQ(m.vertices, kVertices);  // %.17g round-trips doubles
  EXPECT_EQ(m.faces, kFaces);
}

TEST(MeshWrite, PlyWithoutColoursReadsBack) {
  ScratchDir dir;
  const std::string path = dir.file("t.ply");
  io::write_colored_ply(path, kVertices, kFaces, {});
  EXPECT_EQ(read_bytes(path).find("red"), std::string::npos);
  const io::TriangleSoup m = io::read_mesh(path);
  EXPECT_EQ(m.faces, kFaces);
  for (size_t i = 0; i < kVertices.size(); ++i) EXPECT_NEAR(m.vertices[i], kVertices[i], 1e-7);
}

TEST(MeshWrite, BadIndicesAreRefusedAndNothingIsWritten) {
  ScratchDir dir;
  const std::string path = dir.file("bad.obj");
  EXPECT_THROW(io::write_obj(path, kVertices, {0, 1, 4}), IoError);
  EXPECT_THROW(io::write_colored_ply(dir.file("bad.ply"), kVertices, kFaces, {{1, 2, 3}}), IoError);
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(dir.file("bad.ply")));
}

}  // namespace
