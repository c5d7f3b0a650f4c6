// Surface sampling: points lie on their face, counts follow the areas, the face
// normal is carried, the same seed gives the same sample; errors for meshes that
// cannot be sampled. Unit-sphere normalisation on a known cloud.
#include "geograd/points/surface_sample.h"

#include <gtest/gtest.h>

#include <cmath>

#include "geograd/core/error.h"
#include "geograd/points/unit_sphere.h"

namespace geograd::points {
namespace {

// Two triangles in z = 0 with areas 0.5 (face 0) and 1.5 (face 1, a 1 x 3 half
// rectangle), plus a degenerate face 2 (three collinear corners).
const std::vector<double> kVerts = {0, 0, 0, 1, 0, 0, 0, 1, 0, 2, 0, 0, 3, 0, 0, 2, 3, 0, 5, 5, 5, 6, 6, 6, 7, 7, 7};
const std::vector<int32_t> kFaces = {0, 1, 2, 3, 4, 5, 6, 7, 8};

TEST(SurfaceSample, PointsLieOnTheirFaceAndCountsFollowArea) {
  const int64_t n = 20000;
  const SurfaceSample s = sample_surface(kVerts, kFaces, n, 42);
  ASSERT_EQ(s.points.size(), 3u * n);
  ASSERT_EQ(s.face.size(), size_t(n));
  int64_t count[3] = {0, 0, 0};
  for (int64_t i = 0; i < n; ++i) {
    const float x = s.points[3 * i], y = s.points[3 * i + 1], z = s.points[3 * i + 2];
    const int32_t f = s.face[i];
    ASSERT_TRUE(f == 0 || f == 1) << "degenerate face drawn at point " << i;
    ++count[f];
    EXPECT_EQ(z, 0.0f);
    if (f == 0) {
      EXPECT_GE(x, -1e-6f);
      EXPECT_GE(y, -1e-6f);
      EXPECT_LE(x + y, 1 + 1e-6f);
    } else {  // triangle (2,0) (3,0) (2,3): x >= 2, y >= 0, y <= 3 (3 - x)
      EXPECT_GE(x, 2 - 1e-6f);
      EXPECT_GE(y, -1e-6f);
      EXPECT_LE(y, 3 * (3 - x) + 1e-5f);
    }
    EXPECT_EQ(s.normals[3 * i + 2], 1.0f);  // counter-clockwise in z = 0: normal +z
  }
  EXPECT_EQ(count[2], 0);
  // Binomial(20000, 0.25): sd ~ 61; allow 5 sd.
  EXPECT_NEAR(static_cast<double>(count[0]), 0.25 * n, 5 * 61.3);
}

TEST(SurfaceSample, UniformWithinTheTriangle) {
  // On the unit right triangle, the mean point is the centroid (1/3, 1/3) and the
  // fraction with x + y < 1/2 is the area ratio 1/4 (sqrt trick; naive
  // barycentrics would cluster at a corner).
  const SurfaceSample s = sample_surface({0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 2}, 40000, 7);
  double mx = 0, my = 0;
  int64_t inner = 0;
  for (int64_t i = 0; i < 40000; ++i) {
    mx += s.points[3 * i], my += s.points[3 * i + 1];
    inner += s.points[3 * i] + s.points[3 * i + 1] < 0.5f;
  }
  EXPECT_NEAR(mx / 40000, 1.0 / 3, 0.005);
  EXPECT_NEAR(my / 40000, 1.0 / 3, 0.005);
  EXPECT_NEAR(inner / 40000.0, 0.25, 0.01);
}

TEST(SurfaceSample, DeterministicForASeed) {
  const SurfaceSample a = sample_surface(kVerts, kFaces, 500, 3), b = sample_surface(kVerts, kFaces, 500, 3);
  const SurfaceSample c = sample_surface(kVerts, kFaces, 500, 4);
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(a.face, b.face);
  EXPECT_NE(a.points, c.points);
}

TEST(SurfaceSample, Errors) {
  EXPECT_THROW(sample_surface(kVerts, {}, 10, 1), Error);
  EXPECT_THROW(sample_surface(kVerts, {6, 7, 8}, 10, 1), Error);  // zero total area
  EXPECT_THROW(sample_surface(kVerts, {0, 1, 9}, 10, 1), Error);  // index out of range
  EXPECT_THROW(sample_surface(kVerts, kFaces, 0, 1), Error);
  try {
    sample_surface(kVerts, {6, 7, 8}, 10, 1);
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("zero total area"), std::string::npos) << e.what();
  }
}

TEST(NormalizeUnitSphere, CentresAndScales) {
  std::vector<float> xyz = {1, 1, 1, 3, 1, 1, 2, 1, 1};  // centroid (2, 1, 1), farthest 1 away
  fit_unit_sphere(xyz, "test");
  EXPECT_EQ(xyz, (std::vector<float>{-1, 0, 0, 1, 0, 0, 0, 0, 0}));
  std::vector<float> same = {2, 2, 2, 2, 2, 2};
  try {
    fit_unit_sphere(same, "cloud.xyz");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cloud.xyz: all 2 points coincide"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace geograd::points
