// `geograd compare` and `geograd reconstruct` end to end: results in text and
// JSON, and bad command lines and inputs with their exit codes and nothing written.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>

#include "geograd/io/mesh_io.h"
#include "geograd/io/mesh_write.h"
#include "io/cli_fixture.h"
#include "recon/test_meshes.h"

using geograd::testing::contains;
using geograd::testing::Outcome;
using geograd::testing::read_bytes;
using geograd::testing::write_bytes;

namespace {

const std::string kMeshData = std::string(GEOGRAD_TEST_DATA) + "/mesh/";
const std::string kFandisk = std::string(GEOGRAD_SHARED_DATA) + "/libigl-tutorial-data/fandisk.off";

class CliRecon : public geograd::testing::CliFixture {
 protected:
  std::string torus_file() {
    const geograd::io::TriangleSoup t = geograd::testing::torus(24, 12);
    const std::string path = dir.file("torus.obj");
    geograd::io::write_obj(path, t.vertices, t.faces);
    return path;
  }
  std::string quoted(const std::string& p) { return "'" + p + "'"; }
  // n points of the unit sphere (a Fibonacci lattice) as XYZ text, or as ASCII PLY
  // with their outward normals.
  std::string sphere_cloud(const std::string& name, int n, bool with_normals) {
    std::string text = with_normals ? "ply\nformat ascii 1.0\nelement vertex " + std::to_string(n) +
                                          "\nproperty float x\nproperty float y\nproperty float z\nproperty float "
                                          "nx\nproperty float ny\nproperty float nz\nend_header\n"
                                    : "";
    for (int i = 0; i < n; ++i) {
      const double z = 1 - 2 * (i + 0.5) / n, r = std::sqrt(1 - z * z), a = M_PI * (3 - std::sqrt(5.0)) * i;
      const double p[3] = {r * std::cos(a), r * std::sin(a), z};
      for (int k = 0; k < (with_normals ? 2 : 1); ++k)
        for (double x : p) text += std::to_string(x) + " ";
      text += "\n";
    }
    const std::string path = dir.file(name);
    write_bytes(path, text);
    return path;
  }
  // Nothing but the command's own stdout / stderr captures in the scratch folder.
  std::set<std::string> files() {
    std::set<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(dir.path())) names.insert(e.path().filename().string());
    names.erase("stdout");
    names.erase("stderr");
    return names;
  }
};

TEST_F(CliRecon, CompareJsonOfAMeshWithItselfHasTheDocumentedKeys) {
  const std::string t = torus_file();
  const Outcome r = run("compare " + quoted(t) + " " + quoted(t) + " --samples 5000 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  std::set<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.insert(k);
  const std::set<std::string> expected = {
      "chamfer_l1", "chamfer_l2",   "hausdorff", "normal_consistency", "fscore",         "threshold",
      "samples",    "vertices",     "faces",     "degenerate_faces",   "min_angle_deg",  "angles_30_90",
      "radius_ratio", "manifold",   "boundary_loops", "components",    "genus",          "self_intersections",
      "curvature_alignment", "alignment_angle_deg"};
  EXPECT_EQ(keys, expected);
  EXPECT_LT(j["chamfer_l1"].get<double>(), 1e-6);
  EXPECT_EQ(j["fscore"].get<double>(), 1.0);
  EXPECT_EQ(j["samples"], 5000);
  EXPECT_EQ(j["genus"]["a"], 1);
  EXPECT_EQ(j["genus"]["b"], 1);
  EXPECT_EQ(j["manifold"]["a"], true);
  EXPECT_EQ(j["vertices"]["b"], 24 * 12);
  EXPECT_EQ(j["curvature_alignment"]["a"], j["curvature_alignment"]["b"]);
  EXPECT_GT(j["curvature_alignment"]["a"].get<double>(), 0.9);  // a (u, v) grid on a torus follows its directions
}

TEST_F(CliRecon, CompareTextShowsDistancesAndBothMeshes) {
  const std::string t = torus_file();
  const Outcome r = run("compare " + quoted(t) + " " + quoted(kMeshData + "nonmanifold_edge.obj") + " --samples 500");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* part : {"chamfer L1", "hausdorff", "F-score", "genus                   1           -\n",
                           "manifold                yes         no\n"})
    EXPECT_TRUE(contains(r.out, part)) << part << " not in:\n" << r.out;
}

TEST_F(CliRecon, CompareRefusesBadInputs) {
  const std::string t = torus_file();
  EXPECT_EQ(run("compare " + quoted(t) + " " + quoted(dir.file("missing.obj"))).exit_code, 1);
  EXPECT_EQ(run("compare " + quoted(t) + " " + quoted(kMeshData + "garbage.off")).exit_code, 1);
  EXPECT_EQ(run("compare " + quoted(t) + " " + quoted(t) + " --samples 0").exit_code, 2);
  EXPECT_EQ(run("compare " + quoted(t) + " " + quoted(t) + " --samples 1e12").exit_code, 2);
  EXPECT_EQ(run("compare " + quoted(t) + " " + quoted(t) + " --threshold -1").exit_code, 2);
  EXPECT_EQ(run("compare " + quoted(t)).exit_code, 2);
}

TEST_F(CliRecon, ReconstructWritesAMeshNearTheBudget) {
  if (!std::filesystem::exists(kFandisk)) GTEST_SKIP() << "shared data not found under " << GEOGRAD_SHARED_DATA;
  const std::string out = dir.file("fandisk.obj");
  const Outcome r = run("reconstruct " + quoted(kFandisk) + " --out " + quoted(out) + " --vertices 2000 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["vertices"].get<double>(), 2000, 200);
  EXPECT_EQ(j["method"], "isotropic");
  EXPECT_EQ(j["input_faces"], 14454);  // fandisk.off
  EXPECT_EQ(j["manifold"], true);
  EXPECT_GT(j["min_angle_deg"].get<double>(), 10);
  for (const char* stage : {"repair", "sharp_edges", "remesh", "write", "total"})
    EXPECT_TRUE(j["seconds"].contains(stage)) << stage;
  const geograd::io::TriangleSoup m = geograd::io::read_mesh(out);
  EXPECT_EQ(m.num_vertices(), j["vertices"].get<int64_t>());
  EXPECT_EQ(m.num_faces(), j["faces"].get<int64_t>());

  const std::string ply = dir.file("fandisk.ply");
  const Outcome text = run("reconstruct " + quoted(kFandisk) + " --out " + quoted(ply) + " --target-edge 0.2");
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_TRUE(contains(text.out, "min angle")) << text.out;
  EXPECT_TRUE(contains(text.out, "seconds: repair")) << text.out;
  EXPECT_GT(geograd::io::read_mesh(ply).num_faces(), 0);
}

TEST_F(CliRecon, ReconstructRefusesBadCommandLinesAndWritesNothing) {
  const std::string input = dir.file("t.obj");
  write_bytes(input, read_bytes(kMeshData + "tetrahedron.obj"));
  const std::string out = quoted(dir.file("out.obj"));
  const std::string in = quoted(input);
  struct Case {
    std::string args;
    int exit_code;
  };
  const Case cases[] = {
      {"reconstruct " + quoted(dir.file("missing.obj")) + " --out " + out, 1},
      {"reconstruct " + quoted(kMeshData + "garbage.off") + " --out " + out, 1},
      {"reconstruct " + in + " --out " + out + " --vertices 0", 2},
      {"reconstruct " + in + " --out " + out + " --vertices 1.5", 2},
      {"reconstruct " + in + " --out " + out + " --vertices 100 --target-edge 0.1", 2},
      {"reconstruct " + in + " --out " + out + " --target-edge 0", 2},
      {"reconstruct " + in + " --out " + in, 2},
      {"reconstruct " + in + " --out " + quoted(dir.file("out.stl")), 2},
      {"reconstruct " + in + " --out " + out + " --method nope", 2},
      {"reconstruct " + in + " --out " + out + " --method dsr --align sideways", 2},
      {"reconstruct " + in + " --out " + out + " --adaptive", 1},  // isotropic is uniform: the library refuses
      {"reconstruct " + in + " --out " + out + " --align curvature", 1},
      {"reconstruct " + in, 2},
  };
  const std::string before = read_bytes(input);
  for (const Case& c : cases) {
    const Outcome r = run(c.args);
    EXPECT_EQ(r.exit_code, c.exit_code) << c.args << "\n" << r.err;
    EXPECT_TRUE(contains(r.err, "geograd: ")) << c.args;
    EXPECT_EQ(files(), std::set<std::string>{"t.obj"}) << c.args;
  }
  EXPECT_EQ(read_bytes(input), before);
}

TEST_F(CliRecon, ReconstructOfAMeshWithoutAreaIsAnErrorAndWritesNothing) {
  const std::string input = dir.file("flat.obj");
  write_bytes(input, "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n");
  const Outcome r = run("reconstruct " + quoted(input) + " --out " + quoted(dir.file("out.ply")));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_TRUE(contains(r.err, "flat.obj")) << r.err;
  EXPECT_EQ(files(), std::set<std::string>{"flat.obj"});
}

// A non-manifold fin no chart can take: dsr keeps it as it is and --json says which
// part failed and why.
TEST_F(CliRecon, ReconstructJsonListsTheChartsThatFailed) {
  const std::string out = dir.file("out.ply");
  const Outcome r = run("reconstruct " + quoted(kMeshData + "nonmanifold_edge.obj") + " --out " + quoted(out) +
                        " --method dsr --target-edge 0.3 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["failed_charts"].size(), 1u) << r.out;
  const nlohmann::json& f = j["failed_charts"][0];
  EXPECT_EQ(f["chart"], -1);
  EXPECT_EQ(f["faces"], 1);
  EXPECT_TRUE(contains(f["reason"].get<std::string>(), "non-manifold")) << f;
  EXPECT_EQ(f["outcome"], "kept as they are");
  EXPECT_TRUE(contains(r.err, "kept as they are")) << r.err;

  const Outcome clean = run("reconstruct " + quoted(kMeshData + "tetrahedron.obj") + " --out " + quoted(out) +
                            " --method dsr --vertices 50 --adaptive --align curvature --json");
  ASSERT_EQ(clean.exit_code, 0) << clean.err;
  const nlohmann::json c = nlohmann::json::parse(clean.out);
  EXPECT_TRUE(c["failed_charts"].empty());
  EXPECT_TRUE(c["seconds"].contains("curvature"));
  // Four vertices are too few for a jet fit: the sizes stay uniform, and it says so.
  EXPECT_TRUE(contains(c["warnings"].dump(), "too few neighbours for a curvature fit")) << c["warnings"];
}

TEST_F(CliRecon, ReconstructMeshesAPointCloudWithPoissonOrAdvancingFront) {
  const std::string xyz = sphere_cloud("sphere.xyz", 2000, false);
  const std::string out = dir.file("sphere.ply");
  const Outcome r = run("reconstruct " + quoted(xyz) + " --out " + quoted(out) + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["method"], "poisson");
  EXPECT_EQ(j["normals"], "estimated");  // an XYZ file has none
  EXPECT_EQ(j["input_points"], 2000);
  EXPECT_EQ(j["used_points"], 2000);
  EXPECT_EQ(j["manifold"], true);
  EXPECT_EQ(j["boundary_loops"], 0);
  for (const char* stage : {"outliers", "simplify", "normals", "surface", "write", "total"})
    EXPECT_TRUE(j["seconds"].contains(stage)) << stage;
  EXPECT_EQ(geograd::io::read_mesh(out).num_faces(), j["faces"].get<int64_t>());

  const std::string ply = sphere_cloud("sphere_normals.ply", 2000, true);
  const Outcome kept = run("reconstruct " + quoted(ply) + " --out " + quoted(dir.file("kept.obj")) + " --json");
  ASSERT_EQ(kept.exit_code, 0) << kept.err;
  EXPECT_EQ(nlohmann::json::parse(kept.out)["normals"], "kept");

  const Outcome afront = run("reconstruct " + quoted(ply) + " --out " + quoted(dir.file("afront.ply")) +
                             " --method afront --normals estimate --grid-cell 0.05");
  ASSERT_EQ(afront.exit_code, 0) << afront.err;
  EXPECT_TRUE(contains(afront.out, "(afront from ")) << afront.out;
  EXPECT_TRUE(contains(afront.out, "of 2000 points, normals estimated")) << afront.out;

  const Outcome dsr = run("reconstruct " + quoted(ply) + " --out " + quoted(dir.file("dsr.ply")) +
                          " --method dsr --vertices 400 --steps 30 --json");
  ASSERT_EQ(dsr.exit_code, 0) << dsr.err;
  const nlohmann::json d = nlohmann::json::parse(dsr.out);
  EXPECT_EQ(d["method"], "dsr");
  EXPECT_NEAR(d["vertices"].get<double>(), 400, 40);
  EXPECT_TRUE(d["seconds"].contains("surface") && d["seconds"].contains("relax")) << d["seconds"];
}

TEST_F(CliRecon, ReconstructRefusesFlagsForTheOtherKindOfInput) {
  const std::string cloud = sphere_cloud("c.xyz", 200, false);
  const std::string mesh = dir.file("t.obj");
  write_bytes(mesh, read_bytes(kMeshData + "tetrahedron.obj"));
  const std::string few = dir.file("few.xyz");
  write_bytes(few, "0 0 0\n1 0 0\n0 1 0\n");
  const std::string out = " --out " + quoted(dir.file("out.ply"));
  struct Case {
    std::string args, message;
    int exit_code;
  };
  const Case cases[] = {
      {quoted(cloud) + out + " --target-edge 0.1", "--target-edge is for meshes", 1},
      {quoted(cloud) + out + " --vertices 100", "are for dsr", 1},
      {quoted(cloud) + out + " --method isotropic", "remeshes meshes", 1},
      {quoted(mesh) + out + " --normals estimate", "--normals is for point clouds", 1},
      {quoted(mesh) + out + " --method poisson", "reconstructs point clouds", 1},
      {quoted(few) + out, "3 points", 1},
      {quoted(cloud) + out + " --outliers 60", "--outliers", 2},
      {quoted(cloud) + out + " --normals sideways", "--normals", 2},
      {quoted(cloud) + out + " --neighbours 2", "--neighbours", 2},
  };
  for (const Case& c : cases) {
    const Outcome r = run("reconstruct " + c.args);
    EXPECT_EQ(r.exit_code, c.exit_code) << c.args << "\n" << r.err;
    EXPECT_TRUE(contains(r.err, c.message)) << c.args << "\n" << r.err;
    EXPECT_EQ(files(), (std::set<std::string>{"c.xyz", "t.obj", "few.xyz"})) << c.args;
  }
}

}  // namespace
