// Surfaces from point clouds: Poisson and advancing front on clouds of a sphere
// and a box, with kept and estimated normals, the preparation stages' counts, and
// the inputs they refuse.
#include "geograd/recon/point_surface.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "geograd/core/error.h"
#include "geograd/recon/mesh_quality.h"

namespace {

using geograd::recon::NormalPolicy;
using geograd::recon::PointSurfaceOptions;
using geograd::recon::PointSurfaceResult;
using geograd::recon::SurfaceMethod;
using geograd::recon::reconstruct_from_points;

struct Cloud {
  std::vector<double> xyz, normals;
};

// n points spread evenly over the sphere of `radius` (a Fibonacci lattice), with
// their outward normals.
Cloud sphere_cloud(int n, double radius = 1) {
  Cloud c;
  const double golden = M_PI * (3 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1 - 2 * (i + 0.5) / n, r = std::sqrt(1 - z * z), a = golden * i;
    const double p[3] = {r * std::cos(a), r * std::sin(a), z};
    for (double x : p) c.xyz.push_back(radius * x), c.normals.push_back(x);
  }
  return c;
}

geograd::io::TriangleSoup mesh_of(const PointSurfaceResult& r) {
  geograd::io::TriangleSoup s;
  s.source = "surface";
  s.vertices = r.vertices;
  s.faces = r.faces;
  return s;
}

// The largest distance of a vertex from the sphere of `radius` about the origin.
double sphere_error(const PointSurfaceResult& r, double radius = 1) {
  double worst = 0;
  for (size_t i = 0; i < r.vertices.size(); i += 3)
    worst = std::max(worst, std::abs(std::hypot(r.vertices[i], r.vertices[i + 1], r.vertices[i + 2]) - radius));
  return worst;
}

// Six times the enclosed volume (positive when the faces turn outward).
double signed_volume6(const PointSurfaceResult& r) {
  double v = 0;
  for (size_t f = 0; f < r.faces.size(); f += 3) {
    const double* a = &r.vertices[3 * r.faces[f]];
    const double* b = &r.vertices[3 * r.faces[f + 1]];
    const double* c = &r.vertices[3 * r.faces[f + 2]];
    v += a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0]);
  }
  return v;
}

TEST(PointSurface, PoissonWithTheFilesNormalsIsAClosedSphere) {
  const Cloud c = sphere_cloud(3000);
  PointSurfaceOptions o;
  o.normals = NormalPolicy::Keep;
  const PointSurfaceResult r = reconstruct_from_points(c.xyz, c.normals, o, "sphere");
  const geograd::recon::MeshQuality q = geograd::recon::mesh_quality(mesh_of(r));
  EXPECT_GT(r.num_faces(), 200);  // CGAL's mesh criteria: coarse where the surface is flat
  EXPECT_TRUE(q.manifold());
  EXPECT_TRUE(q.closed());
  EXPECT_EQ(q.components, 1);
  ASSERT_TRUE(q.has_genus);
  EXPECT_EQ(q.genus, 0);
  EXPECT_LT(sphere_error(r), 0.02);
  EXPECT_NEAR(signed_volume6(r) / 6, 4 * M_PI / 3, 0.05 * 4 * M_PI / 3);
  EXPECT_EQ(r.input_points, 3000);
  EXPECT_EQ(r.used_points, 3000);
  EXPECT_NEAR(r.spacing, std::sqrt(4 * M_PI / 3000), 0.5 * std::sqrt(4 * M_PI / 3000));
  ASSERT_EQ(r.stages.size(), 4u);
  EXPECT_EQ(r.stages.back().name, "surface");
}

TEST(PointSurface, EstimatedNormalsPointOutwardAndGiveTheSameSphere) {
  const Cloud c = sphere_cloud(3000, 2.5);
  const PointSurfaceResult r = reconstruct_from_points(c.xyz, {}, PointSurfaceOptions{}, "sphere");
  EXPECT_EQ(r.unoriented, 0);
  EXPECT_LT(sphere_error(r, 2.5), 0.05);
  // The spanning tree orients by the point with the largest z, whose normal it turns up:
  // an inward orientation would give a negative volume.
  EXPECT_NEAR(signed_volume6(r) / 6, 4 * M_PI / 3 * std::pow(2.5, 3), 0.05 * 4 * M_PI / 3 * std::pow(2.5, 3));
  EXPECT_TRUE(geograd::recon::mesh_quality(mesh_of(r)).closed());
}

TEST(PointSurface, AdvancingFrontInterpolatesThePoints) {
  const Cloud c = sphere_cloud(2000);
  PointSurfaceOptions o;
  o.method = SurfaceMethod::AdvancingFront;
  const PointSurfaceResult r = reconstruct_from_points(c.xyz, {}, o, "sphere");
  // Every vertex is an input point, and the sphere is covered: the faces are about
  // twice the points (Euler: F = 2V - 4 when closed).
  EXPECT_LT(sphere_error(r), 1e-12);
  EXPECT_GT(r.num_vertices(), 1950);
  EXPECT_GT(r.num_faces(), 2 * r.num_vertices() - 4 - 40);
  EXPECT_TRUE(geograd::recon::mesh_quality(mesh_of(r)).manifold());
}

TEST(PointSurface, OutliersAndGridSimplificationAreCounted) {
  Cloud c = sphere_cloud(3000);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> far(4, 6);
  for (int i = 0; i < 30; ++i)
    for (int k = 0; k < 3; ++k) c.xyz.push_back((k == i % 3 ? 1 : 0.3) * far(rng)), c.normals.push_back(k == 2);
  PointSurfaceOptions o;
  o.normals = NormalPolicy::Keep;
  o.outlier_percent = 1;
  o.grid_cell = 0.1;
  const PointSurfaceResult r = reconstruct_from_points(c.xyz, c.normals, o, "noisy");
  EXPECT_EQ(r.input_points, 3030);
  EXPECT_GE(r.outliers, 30);  // 1% of 3030 rounded up, the far points first
  EXPECT_LE(r.outliers, 31);
  EXPECT_GT(r.simplified, 1000);
  EXPECT_EQ(r.used_points, r.input_points - r.outliers - r.simplified);
  EXPECT_LT(sphere_error(r), 0.05);
}

TEST(PointSurface, RefusesCloudsItCannotUse) {
  const Cloud c = sphere_cloud(100);
  auto fails = [](const std::vector<double>& xyz, const std::vector<double>& n, const PointSurfaceOptions& o,
                  const std::string& needle) {
    try {
      reconstruct_from_points(xyz, n, o, "cloud.ply");
      ADD_FAILURE() << "no error, expected " << needle;
    } catch (const geograd::Error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("cloud.ply"), std::string::npos) << what;
      EXPECT_NE(what.find(needle), std::string::npos) << what;
    }
  };
  PointSurfaceOptions keep;
  keep.normals = NormalPolicy::Keep;
  fails(c.xyz, {}, keep, "no normals");
  fails({0, 0, 0, 1, 0, 0, 0, 1, 0}, {}, {}, "3 points");
  std::vector<double> nan = c.xyz;
  nan[7] = std::numeric_limits<double>::quiet_NaN();
  fails(nan, {}, {}, "NaN");
  PointSurfaceOptions bad;
  bad.outlier_percent = 50;
  fails(c.xyz, {}, bad, "outlier");
  bad = {};
  bad.normal_neighbours = 3;
  fails(c.xyz, {}, bad, "neighbours");
  bad = {};
  bad.grid_cell = 10;  // one cell holds the whole cloud
  fails(c.xyz, {}, bad, "left after");
  fails(std::vector<double>(300, 1.0), {}, {}, "one position");
}

// dsr remeshes Poisson's sphere at the budget: still one closed sphere, with the
// clean-up pass's well-shaped triangles.
TEST(PointSurface, DsrRemeshesPoissonsSurfaceAtTheBudget) {
  const Cloud c = sphere_cloud(2000);
  PointSurfaceOptions o;
  o.method = SurfaceMethod::Dsr;
  o.normals = NormalPolicy::Keep;
  o.target_vertices = 600;
  o.steps = 60;
  const PointSurfaceResult r = reconstruct_from_points(c.xyz, c.normals, o, "sphere");
  const geograd::recon::MeshQuality q = geograd::recon::mesh_quality(mesh_of(r));
  EXPECT_NEAR(static_cast<double>(r.num_vertices()), 600, 60);
  EXPECT_TRUE(q.manifold());
  EXPECT_TRUE(q.closed());
  EXPECT_EQ(q.genus, 0);
  EXPECT_LT(sphere_error(r), 0.04);  // Poisson's error (under 0.02) and chords of its coarse mesh
  EXPECT_GT(q.angles_30_90, 0.95);
  ASSERT_GT(r.stages.size(), 4u);
  EXPECT_EQ(r.stages[3].name, "surface");
  EXPECT_EQ(r.stages.back().name, "relax");

  PointSurfaceOptions poisson = o;
  poisson.method = SurfaceMethod::Poisson;
  EXPECT_THROW(reconstruct_from_points(c.xyz, c.normals, poisson, "sphere"), geograd::Error);  // a count is for dsr
}

}  // namespace
