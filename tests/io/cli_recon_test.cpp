// `geograd compare` and `geograd reconstruct` end to end: results in text and
// JSON, and bad command lines and inputs with their exit codes and nothing written.
#include <gtest/gtest.h>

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

}  // namespace
