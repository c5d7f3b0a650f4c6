// PCD reading on files Open3D wrote (ascii, binary, binary_compressed, with normals
// and colours, with NaN points), an organized cloud, and every broken file's
// message (tests/data/points/make_pcd_fixtures.py writes them).
#include <gtest/gtest.h>

#include "geograd/io/point_io.h"
#include "io/io_test_util.h"
#include "io/point_fixtures.h"

namespace geograd::io {
namespace {

using testing::expect_io_error;

using testing::kFixtureNormals;
using testing::kFixtureXyz;
using testing::point_fixture;

TEST(PcdIo, OpenThreeDsThreeEncodingsGiveTheSameCloud) {
  for (const char* name : {"cloud_ascii.pcd", "cloud_binary.pcd", "cloud_compressed.pcd"}) {
    SCOPED_TRACE(name);
    const PointCloud c = read_point_cloud(point_fixture(name));
    EXPECT_FALSE(c.is_mesh());
    EXPECT_EQ(c.xyz.to_vector<float>(), kFixtureXyz);
    ASSERT_TRUE(c.normals.defined());
    EXPECT_EQ(c.normals.to_vector<float>(), kFixtureNormals);
    ASSERT_TRUE(c.colors.defined());
    const std::vector<float> rgb = c.colors.to_vector<float>();
    const std::vector<float> expected = {1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1, 0.2f, 0.4f, 0.6f};
    for (size_t i = 0; i < rgb.size(); ++i) EXPECT_NEAR(rgb[i], expected[i], 0.5 / 255) << i;  // 8 bits a channel
    EXPECT_TRUE(c.warnings.empty());
  }
  const PointCloud bare = read_point_cloud(point_fixture("cloud_xyz_only.pcd"));
  EXPECT_EQ(bare.xyz.to_vector<float>(), kFixtureXyz);
  EXPECT_FALSE(bare.normals.defined());
  EXPECT_FALSE(bare.colors.defined());
}

// The same 1,000 points written by Open3D as compressed PCD and as binary PLY.
TEST(PcdIo, CompressedPcdMatchesThePlyOfTheSameWriter) {
  const PointCloud pcd = read_point_cloud(point_fixture("real_compressed.pcd"));
  const PointCloud ply = read_point_cloud(point_fixture("real_binary.ply"));
  ASSERT_EQ(pcd.xyz.shape(), (Shape{1000, 3}));
  EXPECT_EQ(pcd.xyz.to_vector<float>(), ply.xyz.to_vector<float>());
  EXPECT_EQ(pcd.normals.to_vector<float>(), ply.normals.to_vector<float>());
}

TEST(PcdIo, NanPointsAreSkippedAndCounted) {
  const PointCloud c = read_point_cloud(point_fixture("cloud_nan_binary.pcd"));
  EXPECT_EQ(c.xyz.to_vector<float>(), kFixtureXyz);
  ASSERT_EQ(c.warnings.size(), 1u);
  EXPECT_NE(c.warnings[0].find("skipped 2 of 7 points"), std::string::npos) << c.warnings[0];

  const PointCloud organized = read_point_cloud(point_fixture("organized.pcd"));
  ASSERT_EQ(organized.xyz.shape(), (Shape{8, 3}));
  EXPECT_EQ(organized.xyz.to_vector<float>()[3 * 1], 9);  // grid index 1 (row order), between the first two points
  ASSERT_EQ(organized.warnings.size(), 1u);
  EXPECT_NE(organized.warnings[0].find("skipped 4 of 12 points"), std::string::npos) << organized.warnings[0];
  EXPECT_NE(organized.warnings[0].find("organized 4 x 3"), std::string::npos) << organized.warnings[0];
}

TEST(PcdIo, BrokenFilesNameTheFileAndTheProblem) {
  struct Case {
    const char* file;
    std::initializer_list<std::string> parts;
  };
  const Case cases[] = {
      {"truncated_binary.pcd", {"truncated_binary.pcd", "binary PCD data is", "truncated"}},
      {"truncated_compressed.pcd", {"truncated_compressed.pcd", "truncated"}},
      {"corrupt_lzf.pcd", {"corrupt_lzf.pcd", "corrupt LZF"}},
      {"absurd_size.pcd", {"absurd_size.pcd", "4000000000 bytes uncompressed"}},
      {"points_mismatch.pcd", {"points_mismatch.pcd", "POINTS 6 is not WIDTH x HEIGHT"}},
      {"no_z.pcd", {"no_z.pcd", "no field z"}},
      {"no_data_line.pcd", {"no_data_line.pcd", "before its DATA line"}},
      {"all_nan.pcd", {"all_nan.pcd", "no point with finite coordinates", "2 skipped"}},
      {"bad_type.pcd", {"bad_type.pcd", "TYPE 'Q'"}},
      {"rgb_out_of_range.pcd", {"rgb_out_of_range.pcd", "line 12", "does not fit field rgb (TYPE U SIZE 4)"}},
      {"negative_unsigned.pcd", {"negative_unsigned.pcd", "line 11", "-1 does not fit field label (TYPE U SIZE 1)"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file);
    expect_io_error([&] { read_point_cloud(point_fixture(c.file)); }, c.parts);
  }
}

}  // namespace
}  // namespace geograd::io
