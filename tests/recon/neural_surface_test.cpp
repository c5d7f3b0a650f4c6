// The learned implicit surfaces on a sphere's cloud: closed, manifold, near the
// sphere; the same mesh from the same seed; signed-distance samples with the
// right signs and sizes; bad input refused.
#include "geograd/recon/neural_surface.h"

#include <gtest/gtest.h>

#include <cmath>

#include "geograd/core/error.h"
#include "geograd/core/random.h"
#include "geograd/recon/field_samples.h"
#include "geograd/recon/mesh_compare.h"
#include "geograd/recon/mesh_quality.h"
#include "test_meshes.h"

namespace geograd::recon {
namespace {

constexpr double kRadius = 2;
const double kCentre[3] = {1, -2, 0.5};

struct Cloud {
  std::vector<double> xyz, normals;
};

// n points uniform on the sphere of kRadius around kCentre, normals outwards.
Cloud sphere_cloud(int n, uint64_t seed = 1) {
  Rng rng(seed);
  Cloud c;
  for (int i = 0; i < n; ++i) {
    double d[3], len = 0;
    for (double& x : d) x = rng.normal(), len += x * x;
    len = std::sqrt(len);
    for (int k = 0; k < 3; ++k) {
      c.normals.push_back(d[k] / len);
      c.xyz.push_back(kCentre[k] + kRadius * d[k] / len);
    }
  }
  return c;
}

// Small enough for the test suite: a narrow network, few steps, a coarse grid.
// (DeepSDF's 8 default-initialised layers pass little signal at first: its loss
// stays near that of a constant for ~250 steps at this size.)
NeuralSurfaceOptions small() {
  NeuralSurfaceOptions o;
  o.steps = 600;
  o.batch = 1024;
  o.width = 32;
  o.resolution = 32;
  o.samples = 20000;
  return o;
}

io::TriangleSoup reference_sphere() {
  io::TriangleSoup s = testing::icosphere(4, kRadius);
  for (size_t i = 0; i < s.vertices.size(); ++i) s.vertices[i] += kCentre[i % 3];
  return s;
}

void expect_closed_sphere(const NeuralSurfaceResult& r, const char* what) {
  const io::TriangleSoup mesh = testing::soup(r.vertices, r.faces, what);
  const MeshQuality q = mesh_quality(mesh);
  EXPECT_TRUE(q.manifold()) << what;
  EXPECT_TRUE(q.closed()) << what;
  EXPECT_EQ(q.components, 1) << what;
  ASSERT_TRUE(q.has_genus) << what;
  EXPECT_EQ(q.genus, 0) << what;
  CompareOptions c;
  c.samples = 20000;
  const MeshComparison m = compare_meshes(reference_sphere(), mesh, c);
  EXPECT_LT(m.chamfer_l1, 0.02 * kRadius) << what;  // a voxel is 2 / 31 of the unit-sphere frame: 0.13 here
  EXPECT_GT(m.fscore, 0.9) << what;
}

TEST(NeuralSurface, SdfOfASphereCloudIsAClosedSphere) {
  const Cloud c = sphere_cloud(3000);
  const NeuralSurfaceResult r = fit_neural_surface(NeuralField::SignedDistance, c.xyz, c.normals, small(), "sphere");
  expect_closed_sphere(r, "sdf");
  EXPECT_LT(r.loss, 0.02);
  EXPECT_EQ(r.samples, 20000);
  std::vector<std::string> stages;
  for (const RemeshStage& s : r.stages) stages.push_back(s.name);
  EXPECT_EQ(stages, (std::vector<std::string>{"samples", "fit", "field", "marching_cubes"}));
}

TEST(NeuralSurface, OccupancyOfASphereCloudIsAClosedSphere) {
  const Cloud c = sphere_cloud(3000);
  const NeuralSurfaceResult r = fit_neural_surface(NeuralField::Occupancy, c.xyz, c.normals, small(), "sphere");
  expect_closed_sphere(r, "occupancy");
}

TEST(NeuralSurface, SameSeedSameMeshAndProgressWithAnEta) {
  const Cloud c = sphere_cloud(500);
  NeuralSurfaceOptions o = small();
  o.steps = 40;
  o.resolution = 16;
  std::vector<std::string> lines;
  o.progress = [&](const std::string& line) { lines.push_back(line); };
  const NeuralSurfaceResult a = fit_neural_surface(NeuralField::Occupancy, c.xyz, c.normals, o, "sphere");
  ASSERT_EQ(lines.size(), 21u);  // every 2 steps of 40, then the grid
  EXPECT_EQ(lines[0].rfind("occupancy step 2/40: loss ", 0), 0u) << lines[0];
  EXPECT_NE(lines[0].find(" s, ETA "), std::string::npos) << lines[0];
  o.progress = nullptr;
  const NeuralSurfaceResult b = fit_neural_surface(NeuralField::Occupancy, c.xyz, c.normals, o, "sphere");
  EXPECT_EQ(a.vertices, b.vertices);
  EXPECT_EQ(a.faces, b.faces);
  EXPECT_EQ(a.loss, b.loss);
  o.seed = 1;
  const NeuralSurfaceResult d = fit_neural_surface(NeuralField::Occupancy, c.xyz, c.normals, o, "sphere");
  EXPECT_NE(a.loss, d.loss);
}

TEST(FieldSamples, DistancesAroundAUnitSphereCloud) {
  Cloud c = sphere_cloud(4000);
  for (size_t i = 0; i < c.xyz.size(); ++i) c.xyz[i] = (c.xyz[i] - kCentre[i % 3]) / kRadius * 0.9;
  FieldSampleOptions o;
  o.count = 5000;
  const FieldSamples s = sample_signed_distances(c.xyz, c.normals, o);
  ASSERT_EQ(s.size(), 5000);
  const int64_t near = std::llround(o.near_share * 5000);
  int wrong_sign = 0;
  double worst_near = 0;
  for (int64_t i = 0; i < s.size(); ++i) {
    const double r = std::sqrt(s.points[3 * i] * s.points[3 * i] + s.points[3 * i + 1] * s.points[3 * i + 1] +
                               s.points[3 * i + 2] * s.points[3 * i + 2]);
    const double exact = r - 0.9;
    if (std::abs(exact) > 0.02 && (exact > 0) != (s.distance[i] > 0)) ++wrong_sign;
    // Near samples: the smaller bound is within the cloud's spacing (~0.05) of the truth.
    if (i < near) worst_near = std::max(worst_near, std::abs(s.distance[i] - exact));
    EXPECT_LE(std::abs(s.points[3 * i]), 1.3f);
  }
  EXPECT_EQ(wrong_sign, 0);
  EXPECT_LT(worst_near, 0.05);
}

TEST(NeuralSurface, RefusesBadInput) {
  const Cloud c = sphere_cloud(50);
  EXPECT_THROW(fit_neural_surface(NeuralField::SignedDistance, std::vector<double>(30, 1.0), std::vector<double>(30, 0.5),
                                  small(), "same"),
               Error);
  EXPECT_THROW(fit_neural_surface(NeuralField::SignedDistance, {0, 0, 0}, {0, 0, 1}, small(), "one"), Error);
  std::vector<double> short_normals = c.normals;
  short_normals.pop_back();
  EXPECT_THROW(fit_neural_surface(NeuralField::Occupancy, c.xyz, short_normals, small(), "short"), Error);
  NeuralSurfaceOptions bad = small();
  bad.resolution = 4;
  EXPECT_THROW(fit_neural_surface(NeuralField::Occupancy, c.xyz, c.normals, bad, "coarse"), Error);
  try {
    fit_neural_surface(NeuralField::SignedDistance, std::vector<double>(30, 1.0), std::vector<double>(30, 0.5), small(),
                       "same.ply");
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("same.ply: all points are at one position"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace geograd::recon
