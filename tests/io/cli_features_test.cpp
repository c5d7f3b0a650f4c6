// `geograd features` end to end: the file it writes (operators and HKS a reader can
// use), its summaries, and bad command lines and meshes with their exit codes.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "geograd/io/mesh_write.h"
#include "geograd/io/safetensors.h"
#include "io/cli_fixture.h"
#include "recon/test_meshes.h"

using geograd::testing::contains;
using geograd::testing::Outcome;

namespace {

class CliFeatures : public geograd::testing::CliFixture {
 protected:
  std::string torus_file() {
    const geograd::io::TriangleSoup t = geograd::testing::torus(20, 10, 3, 1);
    const std::string path = dir.file("torus.obj");
    geograd::io::write_obj(path, t.vertices, t.faces);
    return path;
  }
  static std::string quoted(const std::string& p) { return "'" + p + "'"; }
};

TEST_F(CliFeatures, WritesOperatorsAndHksThatAgree) {
  const std::string out = dir.file("torus.safetensors");
  const Outcome r = run("features " + quoted(torus_file()) + " --out " + quoted(out) + " --eigen 20 --hks 4 --normalize --json",
                        "--threads 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["vertices"], 200);
  EXPECT_EQ(j["eigenpairs"], 20);
  EXPECT_EQ(j["evals"].size(), 20u);
  EXPECT_EQ(j["hks_times"].size(), 4u);
  EXPECT_EQ(j["normalized"], true);

  const geograd::io::TensorFile f = geograd::io::read_safetensors(out);
  for (const char* name : {"vertices", "faces", "mass", "evals", "evecs", "frames", "L.row_offsets", "L.columns",
                           "L.values", "gradX.values", "gradY.values", "hks"})
    EXPECT_TRUE(f.tensors.count(name)) << name;
  EXPECT_EQ(f.tensors.at("hks").shape(), (geograd::Shape{200, 4}));
  EXPECT_EQ(f.metadata.at("hks_times"), "0.01,0.046415888336127774,0.21544346900318834,1");  // numpy.logspace(-2, 0, 4)
  // The HKS is the eigenbasis' own: hks(x, t) = sum_k exp(-lambda_k t) phi_k(x)^2.
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const Eigen::Map<const RowMajor> evecs(f.tensors.at("evecs").data<double>(), 200, 20);
  const Eigen::Map<const Eigen::VectorXd> evals(f.tensors.at("evals").data<double>(), 20);
  const Eigen::Map<const RowMajor> hks(f.tensors.at("hks").data<double>(), 200, 4);
  const Eigen::VectorXd expected = evecs.cwiseAbs2() * (-1.0 * evals.array()).exp().matrix();
  EXPECT_LT((hks.col(3) - expected).cwiseAbs().maxCoeff(), 1e-12);
  // Normalised: unit radius about the mean.
  const Eigen::Map<const RowMajor> v(f.tensors.at("vertices").data<double>(), 200, 3);
  EXPECT_NEAR(v.rowwise().norm().maxCoeff(), 1, 1e-12);

  const Outcome text = run("features " + quoted(torus_file()) + " --out " + quoted(out) + " --eigen 8 --hks 0", "--threads 1");
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_TRUE(contains(text.out, "200 vertices, 400 faces")) << text.out;
  EXPECT_TRUE(contains(text.out, "8 eigenpairs")) << text.out;
  EXPECT_FALSE(geograd::io::read_safetensors(out).tensors.count("hks"));
}

TEST_F(CliFeatures, RefusesBadCommandLinesAndMeshes) {
  const std::string t = quoted(torus_file());
  const std::string out = quoted(dir.file("o.safetensors"));
  struct Case {
    std::string args;
    int exit_code;
    const char* message;
  };
  const Case cases[] = {
      {"features " + t, 2, "--out"},
      {"features " + t + " --out " + quoted(dir.file("o.npz")), 2, ".safetensors"},
      {"features " + t + " --out " + out + " --eigen 0", 2, "--eigen"},
      {"features " + t + " --out " + out + " --eigen 1.5", 2, "--eigen"},
      {"features " + t + " --out " + out + " --hks -1", 2, "--hks"},
      {"features " + t + " --out " + out + " --eigen 500", 1, "500 eigenpairs asked of a mesh with 200 vertices"},
      {"features " + quoted(dir.file("missing.obj")) + " --out " + out, 1, "missing.obj"},
      {"features " + t + " --out " + quoted(dir.file("no/such/dir/o.safetensors")), 1, "no/such/dir"},
  };
  for (const Case& c : cases) {
    const Outcome r = run(c.args, "--threads 1");
    EXPECT_EQ(r.exit_code, c.exit_code) << c.args << "\n" << r.err;
    EXPECT_TRUE(contains(r.err, c.message)) << c.args << "\n" << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir.file("o.safetensors"))) << c.args;
  }
}

}  // namespace
