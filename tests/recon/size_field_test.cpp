// recon::curvature_edge_scale: uniform where curvature is, shorter edges where the
// surface bends more, normalised to keep the vertex count, bounded by the method's
// range of areas.
#include "geograd/recon/size_field.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "geograd/core/error.h"
#include "recon/test_meshes.h"

namespace {

using namespace geograd;
using namespace geograd::testing;

// Per vertex: a third of the area of its faces.
std::vector<double> vertex_areas(const io::TriangleSoup& m) {
  std::vector<double> a(static_cast<size_t>(m.num_vertices()), 0.0);
  for (int64_t f = 0; f < m.num_faces(); ++f) {
    const int32_t* c = &m.faces[3 * f];
    double e1[3], e2[3];
    for (int k = 0; k < 3; ++k)
      e1[k] = m.vertices[3 * c[1] + k] - m.vertices[3 * c[0] + k], e2[k] = m.vertices[3 * c[2] + k] - m.vertices[3 * c[0] + k];
    const double area =
        0.5 * std::hypot(e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]);
    for (int k = 0; k < 3; ++k) a[c[k]] += area / 3;
  }
  return a;
}

// Up to the noise of the jet fit, which the quantiles must not stretch to the full
// range of sizes (4.6 to 1).
TEST(SizeField, IsUniformWhereCurvatureIs) {
  for (const io::TriangleSoup& m : {open_grid(12), icosphere(3)}) {
    SCOPED_TRACE(m.source);
    for (double s : recon::curvature_edge_scale(m, recon::principal_curvatures(m))) EXPECT_NEAR(s, 1, 0.03);
  }
}

// A torus bends more on its inner side (|k1| + |k2| = 1/r + |cos w| / (R + r cos w):
// 4.2 inside, 3.2 outside): shorter edges there, longer outside, within the
// method's sqrt(21) range (this curvature varies by less than the spread floor, so
// by less), with the area-weighted mean of 1 / scale^2 at 1.
TEST(SizeField, ShortensEdgesWhereTheSurfaceBendsMoreAndKeepsTheCount) {
  const io::TriangleSoup m = torus(64, 32, 1, 0.4);
  const std::vector<double> scale = recon::curvature_edge_scale(m, recon::principal_curvatures(m));
  const std::vector<double> area = vertex_areas(m);
  double inner = 0, outer = 0, n_inner = 0, n_outer = 0, total = 0, inverse = 0;
  for (int64_t v = 0; v < m.num_vertices(); ++v) {
    const double radius = std::hypot(m.vertices[3 * v], m.vertices[3 * v + 1]);
    if (radius < 0.8) inner += scale[v], ++n_inner;
    if (radius > 1.2) outer += scale[v], ++n_outer;
    total += area[v], inverse += area[v] / (scale[v] * scale[v]);
  }
  EXPECT_LT(inner / n_inner * 1.15, outer / n_outer);
  EXPECT_NEAR(inverse / total, 1, 1e-9);
  const auto [lo, hi] = std::minmax_element(scale.begin(), scale.end());
  EXPECT_LE(*hi / *lo, std::sqrt(21.0) + 1e-9);
  EXPECT_GT(*hi / *lo, 1.3);
}

TEST(SizeField, IsUniformWhereNoCurvatureCouldBeFitted) {
  const io::TriangleSoup t = tetrahedron(0);  // 4 vertices: a degree-2 fit needs 6 points
  const recon::PrincipalCurvatures c = recon::principal_curvatures(t);
  ASSERT_EQ(c.unfitted.size(), 4u);
  EXPECT_EQ(recon::curvature_edge_scale(t, c), std::vector<double>(4, 1.0));
}

TEST(SizeField, CurvaturesOfAnotherMeshAreAnError) {
  const io::TriangleSoup grid = open_grid(4);
  EXPECT_THROW(recon::curvature_edge_scale(grid, recon::principal_curvatures(icosphere(1))), Error);
}

}  // namespace
