// `geograd reconstruct CLOUD --method sdf | occupancy` end to end: a closed mesh,
// progress on stderr, the fit in --json, and the learned methods' flags refused
// where they do not apply.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "geograd/core/random.h"
#include "geograd/io/mesh_io.h"
#include "io/cli_fixture.h"

using geograd::testing::contains;
using geograd::testing::Outcome;

namespace {

class CliNeuralRecon : public geograd::testing::CliFixture {
 protected:
  // n points on the unit sphere with outward normals, as "x y z nx ny nz".
  std::string sphere_cloud(int n = 2000) {
    const std::string path = dir.file("sphere.xyz");
    std::ofstream f(path);
    geograd::Rng rng(2);
    for (int i = 0; i < n; ++i) {
      double d[3], len = 0;
      for (double& x : d) x = rng.normal(), len += x * x;
      len = std::sqrt(len);
      f << d[0] / len << ' ' << d[1] / len << ' ' << d[2] / len << ' ' << d[0] / len << ' ' << d[1] / len << ' '
        << d[2] / len << '\n';
    }
    return path;
  }
  static std::string q(const std::string& p) { return "'" + p + "'"; }
  static constexpr const char* kSmall = " --steps 600 --width 32 --batch 1024 --resolution 24";
};

TEST_F(CliNeuralRecon, SdfWritesAClosedMeshAndReportsTheFit) {
  const std::string out = dir.file("sphere.ply");
  const Outcome r = run("reconstruct " + q(sphere_cloud()) + " --out " + q(out) + " --method sdf --seed 3 --json" + kSmall);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["method"], "sdf");
  EXPECT_EQ(j["normals"], "kept");
  EXPECT_EQ(j["steps"], 600);
  EXPECT_EQ(j["resolution"], 24);
  EXPECT_EQ(j["seed"], 3);
  EXPECT_GT(j["parameters"].get<int64_t>(), 5000);
  EXPECT_LT(j["loss"].get<double>(), 0.05);
  EXPECT_EQ(j["manifold"], true);
  EXPECT_EQ(j["boundary_loops"], 0);
  for (const char* stage : {"normals", "samples", "fit", "field", "marching_cubes", "write", "total"})
    EXPECT_TRUE(j["seconds"].contains(stage)) << stage;
  EXPECT_TRUE(contains(r.err, "sdf step 600/600: loss ")) << r.err;
  EXPECT_TRUE(contains(r.err, "ETA")) << r.err;
  const geograd::io::TriangleSoup m = geograd::io::read_mesh(out);
  EXPECT_EQ(m.num_faces(), j["faces"].get<int64_t>());
  for (int64_t v = 0; v < m.num_vertices(); ++v) {
    const double* p = &m.vertices[3 * v];
    EXPECT_NEAR(std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]), 1.0, 0.1);
  }
}

TEST_F(CliNeuralRecon, OccupancyTextSummaryNamesTheFit) {
  const Outcome r =
      run("reconstruct " + q(sphere_cloud()) + " --out " + q(dir.file("s.obj")) + " --method occupancy" + kSmall);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "(occupancy from 2000 of 2000 points")) << r.out;
  EXPECT_TRUE(contains(r.out, "steps to loss")) << r.out;
  EXPECT_TRUE(contains(r.out, ", manifold, 0 boundary loops")) << r.out;
}

TEST_F(CliNeuralRecon, SparseCloudForTheResolutionIsAWarning) {
  const Outcome r = run("reconstruct " + q(sphere_cloud(300)) + " --out " + q(dir.file("s.ply")) +
                        " --method sdf --steps 600 --width 32 --batch 1024 --resolution 64 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(contains(j["warnings"].dump(), "the cloud is sparse for a grid of 64 points per axis")) << j["warnings"];
  EXPECT_TRUE(contains(r.err, "warning")) << r.err;
}

TEST_F(CliNeuralRecon, LearnedFlagsOnlyWhereTheyApply) {
  const std::string cloud = q(sphere_cloud()), out = q(dir.file("o.ply"));
  const Outcome poisson = run("reconstruct " + cloud + " --out " + out + " --resolution 32");
  EXPECT_EQ(poisson.exit_code, 1);
  EXPECT_TRUE(contains(poisson.err, "--resolution is for the learned methods")) << poisson.err;
  EXPECT_EQ(run("reconstruct " + cloud + " --out " + out + " --method afront --steps 10").exit_code, 1);
  EXPECT_EQ(run("reconstruct " + cloud + " --out " + out + " --method sdf --resolution 4").exit_code, 2);
  EXPECT_EQ(run("reconstruct " + cloud + " --out " + out + " --method sdf --width 0").exit_code, 2);
  const std::string mesh = std::string(GEOGRAD_TEST_DATA) + "/mesh/tetrahedron.obj";
  const Outcome on_mesh = run("reconstruct " + q(mesh) + " --out " + out + " --width 64");
  EXPECT_EQ(on_mesh.exit_code, 1);
  EXPECT_TRUE(contains(on_mesh.err, "--width is for point clouds")) << on_mesh.err;
  EXPECT_EQ(run("reconstruct " + q(mesh) + " --out " + out + " --method sdf").exit_code, 1);
  EXPECT_FALSE(std::ifstream(dir.file("o.ply")).good());
}

}  // namespace
