// io::write_textured_obj: what it writes reads back as the same mesh, corners with
// and without texture coordinates, and bad indices are refused.
#include "geograd/io/obj_write.h"

#include <gtest/gtest.h>

#include <sstream>

#include "geograd/io/mesh_io.h"
#include "io/io_test_util.h"

namespace {

using namespace geograd;

TEST(TexturedObj, WritesTexturedAndPlainFacesThatReadBack) {
  io::TexturedMesh m;
  m.vertices = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0.5};
  m.texcoords = {0, 0, 0.5, 0, 0.5, 0.5};
  m.faces = {0, 1, 2, 0, 2, 3};
  m.face_texcoords = {0, 1, 2, -1, -1, -1};
  std::ostringstream s;
  io::write_textured_obj(s, m);
  EXPECT_NE(s.str().find("vt 0.5 0.5\n"), std::string::npos);
  EXPECT_NE(s.str().find("f 1/1 2/2 3/3\nf 1 3 4\n"), std::string::npos) << s.str();
  geograd::testing::ScratchDir dir;
  io::write_textured_obj(dir.file("m.obj"), m);
  const io::TriangleSoup back = io::read_mesh(dir.file("m.obj"));
  EXPECT_EQ(back.faces, m.faces);
  EXPECT_EQ(back.vertices, m.vertices);
}

TEST(TexturedObj, RefusesIndicesOutOfRange) {
  io::TexturedMesh m{{0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 0}, {0, 1, 2}, {0, 0, 1}};
  std::ostringstream s;
  EXPECT_THROW(io::write_textured_obj(s, m), IoError);
  m.face_texcoords = {-1, 0, 0};
  EXPECT_THROW(io::write_textured_obj(s, m), IoError);
  m.face_texcoords = {0, 0};
  EXPECT_THROW(io::write_textured_obj(s, m), IoError);
}

}  // namespace
