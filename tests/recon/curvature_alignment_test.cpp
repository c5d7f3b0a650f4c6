// recon::curvature_alignment: a tube meshed along its axis and around it follows
// its principal directions; the same tube meshed in diamonds does not; a sphere has
// no direction to follow.
#include "geograd/recon/curvature_alignment.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "geograd/core/error.h"
#include "recon/test_meshes.h"

namespace {

using namespace geograd;
using namespace geograd::testing;

// A unit tube meshed with no edge around it: a lattice of diamonds whose sides run
// at 45 degrees to the axis (arc length and height steps equal), each split along
// its axial diagonal.
io::TriangleSoup diamond_tube(int around, int rows) {
  const double a = 2 * M_PI / around;
  std::vector<double> v;
  std::map<std::pair<int, int>, int32_t> id;  // (p, q) -> vertex, p + q even
  for (int q = 0; q <= 2 * rows; ++q)
    for (int p = q % 2; p < around; p += 2) {
      id[{p, q}] = static_cast<int32_t>(v.size() / 3);
      v.insert(v.end(), {std::cos(p * a), std::sin(p * a), q * a});
    }
  std::vector<int32_t> f;
  for (int q = 1; q < 2 * rows; ++q)
    for (int p = q % 2; p < around; p += 2) {
      const int32_t A = id.at({p, q}), B = id.at({(p + 1) % around, q - 1}), C = id.at({(p + 2) % around, q}),
                    D = id.at({(p + 1) % around, q + 1});
      f.insert(f.end(), {A, B, D, B, C, D});
    }
  return soup(v, f, "diamond tube");
}

TEST(CurvatureAlignment, ATubeMeshedAlongItsDirectionsScoresNearOne) {
  const io::TriangleSoup tube = cylinder(48, 40, 1, 4);
  const recon::CurvatureAlignment a = recon::curvature_alignment(tube, tube, recon::principal_curvatures(tube));
  EXPECT_GT(a.vertices, tube.num_vertices() / 2);  // the rims' fits may fail the anisotropy test
  EXPECT_GT(a.measure, 0.995);
  EXPECT_LT(a.angle_deg, 4);  // a chord around the tube is 180 / 48 degrees off its tangent

  // The same tube meshed in diamonds, measured against the first one's directions:
  // no edge closer than 45 degrees to d1.
  const io::TriangleSoup diamonds = diamond_tube(48, 15);
  const recon::CurvatureAlignment d = recon::curvature_alignment(diamonds, tube, recon::principal_curvatures(tube));
  EXPECT_GT(d.vertices, diamonds.num_vertices() / 2);
  EXPECT_NEAR(d.measure, std::cos(M_PI / 4), 0.02);
  EXPECT_NEAR(d.angle_deg, 45, 1);
}

TEST(CurvatureAlignment, ASphereHasNoDirectionToFollow) {
  const io::TriangleSoup s = icosphere(3);
  const recon::CurvatureAlignment a = recon::curvature_alignment(s, s, recon::principal_curvatures(s));
  EXPECT_EQ(a.vertices, 0);
  EXPECT_EQ(a.measure, 0);
}

TEST(CurvatureAlignment, CurvaturesOfAnotherMeshAreAnError) {
  const io::TriangleSoup tube = cylinder(8, 4, 1, 1);
  EXPECT_THROW(recon::curvature_alignment(tube, tube, recon::principal_curvatures(icosphere(1))), Error);
}

}  // namespace
