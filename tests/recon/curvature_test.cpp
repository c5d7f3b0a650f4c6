// recon::principal_curvatures on surfaces with known curvature: a sphere
// (k1 = k2 = 1 / r, normals outward) and an open cylinder (1 / r around it, 0 along
// its axis, the direction of the zero one along the axis).
#include "geograd/recon/curvature.h"

#include <gtest/gtest.h>

#include <cmath>

#include "geograd/core/error.h"
#include "recon/test_meshes.h"

namespace {

using namespace geograd;

TEST(PrincipalCurvatures, SphereHasOneOverRBothWays) {
  const double r = 2.0;
  const io::TriangleSoup mesh = geograd::testing::icosphere(4, r);
  const recon::PrincipalCurvatures c = recon::principal_curvatures(mesh);
  EXPECT_TRUE(c.unfitted.empty());
  for (int64_t v = 0; v < mesh.num_vertices(); ++v) {
    EXPECT_NEAR(c.k1[v], 1 / r, 0.01 / r) << v;
    EXPECT_NEAR(c.k2[v], 1 / r, 0.01 / r) << v;
    double outward = 0, cross = 0;
    for (int k = 0; k < 3; ++k) outward += c.normal[3 * v + k] * mesh.vertices[3 * v + k] / r;
    EXPECT_GT(outward, 0.999) << v;
    // d1 x d2 = normal
    const double* a = &c.d1[3 * v];
    const double* b = &c.d2[3 * v];
    const double n[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    for (int k = 0; k < 3; ++k) cross += n[k] * c.normal[3 * v + k];
    EXPECT_GT(cross, 0.999) << v;
  }
}

TEST(PrincipalCurvatures, CylinderBendsAroundItsAxisOnly) {
  const double r = 1.5;
  const int around = 64, along = 40;
  const io::TriangleSoup mesh = geograd::testing::cylinder(around, along, r, 6.0);
  const recon::PrincipalCurvatures c = recon::principal_curvatures(mesh);
  EXPECT_TRUE(c.unfitted.empty());
  for (int j = 2; j <= along - 2; ++j)  // away from the open ends
    for (int i = 0; i < around; ++i) {
      const int64_t v = j * around + i;
      EXPECT_NEAR(c.k1[v], 1 / r, 0.02 / r) << v;
      EXPECT_NEAR(c.k2[v], 0, 0.02 / r) << v;
      EXPECT_GT(std::abs(c.d2[3 * v + 2]), 0.999) << v;  // along z
      EXPECT_LT(std::abs(c.d1[3 * v + 2]), 0.05) << v;
    }
}

TEST(PrincipalCurvatures, TooFewPointsAreReportedNotFitted) {
  io::TriangleSoup triangle;
  triangle.vertices = {0, 0, 0, 1, 0, 0, 0, 1, 0, 5, 5, 5};
  triangle.faces = {0, 1, 2};
  const recon::PrincipalCurvatures c = recon::principal_curvatures(triangle);
  EXPECT_EQ(c.unfitted, (std::vector<int32_t>{0, 1, 2, 3}));
  EXPECT_THROW(recon::principal_curvatures(triangle, 5), Error);
}

}  // namespace
