// recon::compare_meshes against known distances: a mesh and itself, a sphere
// and the same sphere scaled by 1.01, a far-away copy.
#include "geograd/recon/mesh_compare.h"

#include <gtest/gtest.h>

#include "geograd/core/error.h"
#include "recon/test_meshes.h"

namespace {

using namespace geograd;
using namespace geograd::testing;
using recon::compare_meshes;
using recon::CompareOptions;
using recon::MeshComparison;

io::TriangleSoup scaled(io::TriangleSoup m, double s) {
  for (double& x : m.vertices) x *= s;
  return m;
}

CompareOptions with_samples(int64_t n) {
  CompareOptions o;
  o.samples = n;
  return o;
}

TEST(MeshCompare, AMeshAgainstItselfIsZeroApart) {
  const io::TriangleSoup m = torus(32, 16);
  const MeshComparison c = compare_meshes(m, m, with_samples(20000));
  EXPECT_LT(c.chamfer_l1, 1e-6);  // float samples: rounding only
  EXPECT_LT(c.chamfer_l2, 1e-12);
  EXPECT_LT(c.hausdorff, 1e-6);
  EXPECT_EQ(c.fscore, 1.0);
  EXPECT_NEAR(c.normal_consistency, 1.0, 1e-6);
  EXPECT_EQ(c.samples, 20000);
  EXPECT_EQ(c.a.genus, 1);
  EXPECT_EQ(c.b.genus, 1);
}

TEST(MeshCompare, SphereAgainstItselfScaledBy1_01IsAHundredthApart) {
  const io::TriangleSoup a = icosphere(4), b = scaled(a, 1.01);
  const MeshComparison c = compare_meshes(a, b, with_samples(50000));
  // The faces' points lie within 0.3% of the unit radius, so each distance is 0.01 x (0.997 .. 1).
  EXPECT_NEAR(c.chamfer_l1, 0.01, 0.0003);
  EXPECT_NEAR(c.chamfer_l2, 1e-4, 0.06e-4);
  EXPECT_NEAR(c.hausdorff, 0.01, 0.0003);
  EXPECT_NEAR(c.normal_consistency, 1.0, 1e-3);
  // Default threshold: 1% of A's diagonal (2 sqrt 3): every sample is within it.
  EXPECT_NEAR(c.threshold, 0.02 * std::sqrt(3.0), 0.001);
  EXPECT_EQ(c.fscore, 1.0);
  // A threshold below the gap: no sample is within it.
  CompareOptions tight = with_samples(5000);
  tight.threshold = 0.005;
  EXPECT_EQ(compare_meshes(a, b, tight).fscore, 0.0);
}

TEST(MeshCompare, TheSameSeedGivesTheSameNumbers) {
  const io::TriangleSoup a = icosphere(2), b = scaled(icosphere(3), 1.02);
  const MeshComparison c1 = compare_meshes(a, b, with_samples(3000)), c2 = compare_meshes(a, b, with_samples(3000));
  EXPECT_EQ(c1.chamfer_l1, c2.chamfer_l1);
  EXPECT_EQ(c1.hausdorff, c2.hausdorff);
}

TEST(MeshCompare, PerpendicularSurfacesHaveNormalConsistencyNearZero) {
  // The unit square in z = 0 against the same square stood up in x = 0.5.
  const io::TriangleSoup flat = open_grid(4);
  io::TriangleSoup upright = flat;
  for (int64_t v = 0; v < upright.num_vertices(); ++v) {
    const double x = flat.vertices[3 * v];
    upright.vertices[3 * v] = 0.5;
    upright.vertices[3 * v + 2] = x - 0.5;
  }
  const MeshComparison c = compare_meshes(flat, upright, with_samples(4000));
  EXPECT_LT(c.normal_consistency, 0.5);  // near the crossing the closest face may be either
  EXPECT_GT(c.hausdorff, 0.45);
}

TEST(MeshCompare, MeshesWithoutAreaAndBadOptionsAreErrors) {
  const io::TriangleSoup line = soup({0, 0, 0, 1, 0, 0, 2, 0, 0}, {0, 1, 2}, "line");
  EXPECT_THROW(compare_meshes(line, box(0, 1)), Error);
  EXPECT_THROW(compare_meshes(box(0, 1), line), Error);
  EXPECT_THROW(compare_meshes(box(0, 1), box(0, 1), with_samples(0)), Error);
  CompareOptions negative;
  negative.threshold = -1;
  EXPECT_THROW(compare_meshes(box(0, 1), box(0, 1), negative), Error);
}

}  // namespace
