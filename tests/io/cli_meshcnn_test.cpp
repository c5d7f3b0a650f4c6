// `geograd classify / segment / eval` with the MeshCNN checkpoints shipped in
// data/models on the shipped subsets, as a user runs them after setup, in both
// matmul precisions (--precision bf16 runs the products on AMX where the CPU has
// it; the answers must agree with float32 up to bfloat16 rounding).
#include <filesystem>
#include <nlohmann/json.hpp>
#include <cstdlib>

#include "io/cli_fixture.h"

using geograd::testing::contains;
using geograd::testing::Outcome;

namespace {

const std::string kData = GEOGRAD_REPO_DATA;

class CliMeshcnn : public geograd::testing::CliFixture {
 protected:
  nlohmann::json json_of(const std::string& args, const std::string& precision) {
    const Outcome r = run(args + " --json", "--threads 2 --precision " + precision);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return nlohmann::json::parse(r.out);
  }
};

}  // namespace

// The shipped shrec_16 model knows all 30 classes, the subset has 6: classify the
// subset's test meshes (folder = true class) rather than eval.
TEST_F(CliMeshcnn, ClassifyWithTheShippedModelAgreesAcrossPrecisions) {
  std::string args = "classify --model '" + kData + "/models/shrec_16.safetensors'";
  for (const auto& entry : std::filesystem::directory_iterator(kData + "/shrec_16_mini"))
    if (entry.is_directory()) args += " '" + (entry.path() / "test").string() + "'";
  int correct[2] = {0, 0}, agree = 0, n = 0;
  const nlohmann::json fp32 = json_of(args, "fp32"), bf16 = json_of(args, "bf16");
  ASSERT_EQ(fp32.size(), bf16.size());
  for (size_t i = 0; i < fp32.size(); ++i) {
    const std::string file = fp32[i]["file"];
    const std::string truth = std::filesystem::path(file).parent_path().parent_path().filename().string();
    ++n;
    correct[0] += fp32[i]["class"] == truth;
    correct[1] += bf16[i]["class"] == truth;
    agree += fp32[i]["class"] == bf16[i]["class"];
  }
  ASSERT_EQ(n, 24);
  EXPECT_GE(correct[0], 20);
  EXPECT_GE(agree, n - 1);
  EXPECT_LE(std::abs(correct[0] - correct[1]), 1);
}

// bfloat16 rounding can change which edges MeshPool collapses, so the labels of
// single faces may differ; the accuracy must not.
TEST_F(CliMeshcnn, SegmentationEvalAgreesAcrossPrecisions) {
  const std::string args = "eval --model '" + kData + "/models/human_seg.safetensors' --data '" + kData + "/human_seg_mini'";
  const nlohmann::json fp32 = json_of(args, "fp32"), bf16 = json_of(args, "bf16");
  EXPECT_EQ(fp32["meshes"], 4);
  EXPECT_GT(fp32["soft_accuracy"].get<double>(), 0.8);
  EXPECT_NEAR(bf16["soft_accuracy"].get<double>(), fp32["soft_accuracy"].get<double>(), 0.03);
  EXPECT_NEAR(bf16["face_accuracy"].get<double>(), fp32["face_accuracy"].get<double>(), 0.03);
}

TEST_F(CliMeshcnn, EvalPerFileNamesEveryMesh) {
  const Outcome r = run("eval --model '" + kData + "/models/human_seg.safetensors' --data '" + kData +
                            "/human_seg_mini' --per-file",
                        "--threads 2 --precision bf16");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* mesh : {"shrec__1.obj", "shrec__10.obj", "shrec__11.obj", "shrec__12.obj"})
    EXPECT_TRUE(contains(r.out, std::string(mesh) + ": accuracy ")) << mesh << "\n" << r.out;
  EXPECT_TRUE(contains(r.out, ", face accuracy ")) << r.out;
}

TEST_F(CliMeshcnn, SegmentWritesAColouredMesh) {
  const std::string out = dir.file("seg.ply");
  const nlohmann::json j = json_of("segment --model '" + kData + "/models/human_seg.safetensors' '" + kData +
                                       "/human_seg_mini/test/shrec__12.obj' --out '" + out + "'",
                                   "bf16");
  EXPECT_TRUE(std::filesystem::exists(out));
  EXPECT_GT(j["face_labels"].size(), 1000u);
  EXPECT_EQ(j["legend"].size(), 8u);
}

// What preparing a mesh repaired (faces dropped as the reference drops them) is
// a warning on stderr naming the file, in the JSON too, and silent with --quiet.
TEST_F(CliMeshcnn, RepairedMeshesAreNamedInAWarning) {
  const std::string broken = std::string(GEOGRAD_TEST_DATA) + "/mesh/nonmanifold_edge.obj";
  const std::string seg = "segment --model '" + kData + "/models/human_seg.safetensors' '" + broken + "' --out '" +
                          dir.file("seg.ply") + "'";
  Outcome r = run(seg, "--threads 1");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.err, "geograd: warning: " + broken + ": dropped 1 face")) << r.err;
  const nlohmann::json j = json_of(seg, "fp32");
  // The third face, the vertex it leaves alone, and a mesh far below the model's resolution.
  ASSERT_EQ(j["warnings"].size(), 3u);
  EXPECT_TRUE(contains(j["warnings"][0].get<std::string>(), "third faces on an edge"));
  EXPECT_TRUE(contains(j["warnings"][2].get<std::string>(), "under half the model's input size of 2280"));
  r = run(seg, "--threads 1 --quiet");
  EXPECT_EQ(r.err, "");

  const std::string flat = std::string(GEOGRAD_TEST_DATA) + "/mesh/degenerate_face.obj";
  r = run("classify --model '" + kData + "/models/shrec_16.safetensors' '" + flat + "'", "--threads 1");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.err, "geograd: warning: " + flat + ": dropped 2 faces")) << r.err;
}

TEST_F(CliMeshcnn, UnknownPrecisionIsAUsageError) {
  const Outcome r = run("info '" + kData + "/models/shrec_16.safetensors'", "--precision fp16");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(r.err, "--precision")) << r.err;
}
