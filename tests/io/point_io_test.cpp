// Point-cloud reader: PLY (ascii, binary, with and without normals), XYZ/TXT
// (whitespace, commas, comments), meshes handed back as meshes, a real
// ModelNet40 normal_resampled file, and every broken fixture's message
// (tests/data/points/make_fixtures.py writes them).
#include "geograd/io/point_io.h"

#include <gtest/gtest.h>

#include "io/io_test_util.h"
#include "io/point_fixtures.h"

namespace geograd::io {
namespace {

using testing::expect_io_error;

std::string fixture(const std::string& name) { return testing::point_fixture(name); }
const std::vector<float>& kXyz = testing::kFixtureXyz;
const std::vector<float>& kNormals = testing::kFixtureNormals;

void expect_fixture_cloud(const PointCloud& c, bool normals) {
  EXPECT_FALSE(c.is_mesh());
  ASSERT_EQ(c.xyz.shape(), (Shape{5, 3}));
  EXPECT_EQ(c.xyz.to_vector<float>(), kXyz);
  ASSERT_EQ(c.normals.defined(), normals);
  if (normals) EXPECT_EQ(c.normals.to_vector<float>(), kNormals);
}

TEST(PointIo, PlyAsciiBinaryAndWithoutNormals) {
  expect_fixture_cloud(read_point_cloud(fixture("cloud_ascii.ply")), true);
  expect_fixture_cloud(read_point_cloud(fixture("cloud_binary.ply")), true);
  expect_fixture_cloud(read_point_cloud(fixture("cloud_no_normals.ply")), false);
}

TEST(PointIo, TextCommaAndWhitespace) {
  expect_fixture_cloud(read_point_cloud(fixture("modelnet_rows.txt")), true);
  expect_fixture_cloud(read_point_cloud(fixture("cloud.xyz")), false);
}

TEST(PointIo, RealModelNetNormalResampledFile) {
  const std::string path = std::string(GEOGRAD_SHARED_DATA) + "/modelnet40_normal_resampled_subset/airplane/airplane_0126.txt";
  const PointCloud c = read_point_cloud(path);
  ASSERT_EQ(c.xyz.size(1), 3);
  EXPECT_EQ(c.xyz.size(0), 2048);  // the shared subset keeps the first 2048 of 10,000 rows (SOURCES.md)
  ASSERT_TRUE(c.normals.defined());
  // Row 0 is "-0.068510,-0.087520,0.187900,-0.639100,0.768900,0.020190".
  EXPECT_FLOAT_EQ(c.xyz.data<float>()[0], -0.068510f);
  EXPECT_FLOAT_EQ(c.normals.data<float>()[1], 0.768900f);
  EXPECT_NO_THROW(validate_point_cloud(c.xyz, 1024, path));
}

TEST(PointIo, MeshFilesComeBackAsMeshes) {
  for (const char* name : {"tetrahedron.obj", "tetrahedron.off", "tetrahedron.ply", "tetrahedron.stl"}) {
    const PointCloud c = read_point_cloud(std::string(GEOGRAD_TEST_DATA) + "/mesh/" + name);
    EXPECT_TRUE(c.is_mesh()) << name;
    EXPECT_EQ(c.mesh.num_faces(), 4) << name;
    EXPECT_EQ(c.xyz.size(0), c.mesh.num_vertices()) << name;
  }
  EXPECT_TRUE(is_point_cloud_file("a/b.XYZ"));
  EXPECT_TRUE(is_point_cloud_file("a/b.off"));
  EXPECT_FALSE(is_point_cloud_file("a/b.h5"));
}

TEST(PointIo, BrokenFilesNameTheFileAndTheProblem) {
  const struct {
    const char* file;
    std::vector<std::string> parts;
  } cases[] = {
      {"empty.xyz", {"empty.xyz", "is empty"}},
      {"comments_only.xyz", {"comments_only.xyz", "has no points"}},
      {"nan.xyz", {"nan.xyz", "line 2", "NaN or infinite"}},
      {"inf.txt", {"inf.txt", "line 2", "NaN or infinite"}},
      {"four_columns.txt", {"four_columns.txt", "line 1", "4 values", "expected 3 (x y z) or 6"}},
      {"ragged.txt", {"ragged.txt", "line 2", "3 values, but line 1 has 6"}},
      {"not_a_number.xyz", {"not_a_number.xyz", "line 2", "'x' is not a number"}},
      {"truncated.txt", {"truncated.txt", "line 2", "4 values, but line 1 has 6", "truncated"}},
      {"cloud_binary_truncated.ply", {"cloud_binary_truncated.ply", "truncated", "element 'vertex' row 4"}},
      {"cloud_nan.ply", {"cloud_nan.ply", "vertex 2", "NaN or infinite"}},
      {"missing.xyz", {"missing.xyz", "no such file"}},
      {"make_fixtures.py", {"make_fixtures.py", "unknown point-cloud format '.py'"}},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.file);
    try {
      read_point_cloud(fixture(c.file));
      ADD_FAILURE() << "expected an IoError";
    } catch (const IoError& e) {
      for (const std::string& p : c.parts) EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
    }
  }
}

TEST(PointIo, ValidateCatchesWhatTheModelCannotUse) {
  const std::string same = fixture("coincide.xyz");
  expect_io_error([&] { validate_point_cloud(read_point_cloud(same).xyz, 4, same); },
                  {"all 8 points of " + same + " coincide"});
  const std::string few = fixture("three_points.xyz");
  expect_io_error([&] { validate_point_cloud(read_point_cloud(few).xyz, 1024, few); },
                  {few, "3 points, fewer than the 1024 the model needs"});
  Tensor bad = read_point_cloud(few).xyz.clone();
  bad.data<float>()[4] = std::numeric_limits<float>::infinity();
  expect_io_error([&] { validate_point_cloud(bad, 3, "x.xyz"); }, {"x.xyz: point 1 has a NaN or infinite coordinate"});
  expect_io_error([&] { validate_point_cloud(Tensor::zeros(Shape{4, 2}), 1, "y.xyz"); }, {"y.xyz", "(N, 3) float32"});
  EXPECT_NO_THROW(validate_point_cloud(read_point_cloud(few).xyz, 3, few));
}

}  // namespace
}  // namespace geograd::io
