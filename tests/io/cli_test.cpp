// The `geograd` binary, run as a user would: exit codes (0 ok, 1 runtime failure,
// 2 usage error), results on stdout, one error line on stderr, `info` in text and
// JSON. Needs the geograd target built (GEOGRAD_BINARY_DIR/apps/geograd).
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <nlohmann/json.hpp>

#include "geograd/core/build_info.h"
#include "geograd/io/checkpoint.h"
#include "geograd/nn/checkpoint.h"
#include "geograd/nn/linear.h"
#include "io/cli_fixture.h"

using namespace geograd;
using geograd::testing::read_bytes;
using geograd::testing::contains;
using geograd::testing::Outcome;
using geograd::testing::write_bytes;

namespace {

class Cli : public geograd::testing::CliFixture {
 protected:
  Outcome geograd(const std::string& args) { return run(args); }
  std::string checkpoint() {
    struct Net : nn::Module {
      Net() {
        register_module("fc", std::make_shared<nn::Linear>(3, 4));
        register_buffer("steps", Tensor::zeros({}, DType::I64));
      }
    } net;
    io::CheckpointInfo info;
    info.architecture = "tiny";
    info.class_names = {"a", "b"};
    const std::string path = dir.file("net.safetensors");
    nn::save_checkpoint(path, net, info);
    return path;
  }
};

}  // namespace

TEST_F(Cli, VersionPrintsGeogradAndLibraryVersions) {
  const Outcome r = geograd("--version");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out.rfind("geograd " + geograd_version() + "\n", 0), 0u) << r.out;
  const std::string eigen = std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
                            std::to_string(EIGEN_MINOR_VERSION);
  EXPECT_TRUE(contains(r.out, "Eigen     " + eigen)) << r.out;
  for (const char* lib : {"OpenMesh", "CGAL", "FLANN"}) EXPECT_TRUE(contains(r.out, std::string("\n  ") + lib)) << lib;
  EXPECT_FALSE(contains(r.out, "not available")) << r.out;
  EXPECT_EQ(r.err, "");
}

TEST_F(Cli, HelpListsSubcommandsGlobalFlagsAndExitCodes) {
  const Outcome r = geograd("--help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* part : {"info", "--threads", "--quiet", "--version", "Exit codes", "2  usage error"})
    EXPECT_TRUE(contains(r.out, part)) << part << " not in:\n" << r.out;
}

TEST_F(Cli, InfoListsCheckpointTensorsAndMetadata) {
  const Outcome r = geograd("info '" + checkpoint() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "3 tensors, 17 values")) << r.out;
  EXPECT_TRUE(contains(r.out, "  fc.weight  F32    (4, 3)\n")) << r.out;
  EXPECT_TRUE(contains(r.out, "  steps      I64    ()\n")) << r.out;
  EXPECT_TRUE(contains(r.out, "  architecture: tiny\n")) << r.out;
  EXPECT_TRUE(contains(r.out, "  class_names: [\"a\",\"b\"]\n")) << r.out;
  EXPECT_EQ(r.err, "");
}

TEST_F(Cli, InfoJsonParsesBackToTheHeader) {
  const std::string path = checkpoint();
  const Outcome r = geograd("--quiet info --json '" + path + "' --threads 2");  // globals on either side
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["file"], path);
  EXPECT_EQ(j["format"], "safetensors");
  EXPECT_EQ(j["num_values"], 17);
  EXPECT_EQ(j["data_bytes"], 17 * 4 + 4);
  ASSERT_EQ(j["tensors"].size(), 3u);
  EXPECT_EQ(j["tensors"][1], nlohmann::json({{"name", "fc.weight"}, {"dtype", "F32"}, {"shape", {4, 3}}}));
  EXPECT_EQ(j["metadata"]["architecture"], "tiny");
  EXPECT_EQ(nlohmann::json::parse(j["metadata"]["class_names"].get<std::string>()), nlohmann::json({"a", "b"}));
}

TEST_F(Cli, InfoCountsAMeshInTextAndJson) {
  const std::string mesh = dir.file("square.obj");  // two triangles: an open square
  write_bytes(mesh, "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 1 3 4\n");
  const Outcome text = geograd("info '" + mesh + "'");
  EXPECT_EQ(text.exit_code, 0) << text.err;
  EXPECT_TRUE(contains(text.out, "  boundary edges      4\n")) << text.out;
  const Outcome js = geograd("info --json '" + mesh + "'");
  ASSERT_EQ(js.exit_code, 0) << js.err;
  const nlohmann::json j = nlohmann::json::parse(js.out);
  EXPECT_EQ(j["vertices"], 4);
  EXPECT_EQ(j["faces"], 2);
  EXPECT_EQ(j["edges"], 5);
  EXPECT_EQ(j["boundary_edges"], 4);
  EXPECT_EQ(j["non_manifold_edges"], 0);
  EXPECT_EQ(j["components"], 1);
  EXPECT_EQ(j["closed_manifold"], false);
}

TEST_F(Cli, MissingFileIsARuntimeFailureNamingTheFile) {
  const std::string path = dir.file("absent.safetensors");
  const Outcome r = geograd("info '" + path + "'");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "geograd: error: " + path + ": no such file\n");
  EXPECT_EQ(r.out, "");
}

TEST_F(Cli, BrokenFilesAreRuntimeFailuresOnOneLine) {
  const std::string truncated = dir.file("cut.safetensors");
  write_bytes(truncated, read_bytes(checkpoint()).substr(0, 100));
  Outcome r = geograd("info '" + truncated + "'");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(contains(r.err, truncated + ": truncated")) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;

  r = geograd("info '" + dir.file("notes.txt") + "'");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(contains(r.err, "unknown file type '.txt'")) << r.err;
}

TEST_F(Cli, UsageErrorsExitWithTwo) {
  for (const char* args : {"--bogus info x.safetensors", "info", "info a b", "", "frobnicate", "--threads 0 info x",
                           "--threads many info x"}) {
    SCOPED_TRACE(args);
    const Outcome r = geograd(args);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(r.err.rfind("geograd: usage error: ", 0), 0u) << r.err;
    EXPECT_EQ(r.out, "");
  }
  EXPECT_TRUE(contains(geograd("--bogus info x").err, "--bogus"));
}
