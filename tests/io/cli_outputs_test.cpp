// What the commands guarantee about what they write, tried as a hostile user or
// an unattended root pipeline would: outputs named for what they hold, inputs
// never overwritten, links kept, results on stdout checked, bad flags refused
// before anything runs, untrusted text printed as one printable line.
#include <filesystem>
#include <nlohmann/json.hpp>

#include "geograd/models/meshcnn/model_file.h"
#include "io/cli_fixture.h"

using geograd::testing::contains;
using geograd::testing::Outcome;
using geograd::testing::read_bytes;
namespace fs = std::filesystem;

namespace {

const std::string kData = GEOGRAD_REPO_DATA;
const std::string kHumanModel = kData + "/models/human_seg.safetensors";
const std::string kBody = kData + "/human_seg_mini/test/shrec__12.obj";

class CliOutputs : public geograd::testing::CliFixture {
 protected:
  Outcome segment(const std::string& input, const std::string& out) {
    return run("segment --model '" + kHumanModel + "' '" + input + "' --out '" + out + "'", "--threads 2 -q");
  }
};

}  // namespace

TEST_F(CliOutputs, SegmentWritesOnlyFilesNamedForWhatTheyHold) {
  // The PLY once went to --out whatever its name: `--out o.eseg` overwrote its own PLY with the labels.
  for (const char* name : {"o.eseg", "o.obj", "o"}) {
    const Outcome r = segment(kBody, dir.file(name));
    EXPECT_EQ(r.exit_code, 2) << name << ": " << r.err;
    EXPECT_TRUE(contains(r.err, "must end in .ply")) << r.err;
    EXPECT_FALSE(fs::exists(dir.file(name))) << name;
  }
}

TEST_F(CliOutputs, SegmentNeverOverwritesItsInput) {
  ASSERT_EQ(segment(kBody, dir.file("body.ply")).exit_code, 0);
  const std::string before = read_bytes(dir.file("body.ply"));
  // The coloured PLY is a mesh in its own right: segmenting it into itself is refused.
  const Outcome r = segment(dir.file("body.ply"), dir.file("./body.ply"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "would overwrite the input")) << r.err;
  EXPECT_EQ(read_bytes(dir.file("body.ply")), before);
}

TEST_F(CliOutputs, SegmentFollowsALinkAndWritesItsFilesTogether) {
  fs::create_directories(dir.file("real"));
  fs::create_symlink(dir.file("real/body.ply"), dir.file("body.ply"));
  const Outcome r = segment(kBody, dir.file("body.ply"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(dir.file("body.ply"))) << "the link was replaced by a file";
  EXPECT_TRUE(contains(read_bytes(dir.file("real/body.ply")), "end_header"));
  EXPECT_TRUE(fs::exists(dir.file("body.eseg")));
  for (const auto& e : fs::recursive_directory_iterator(dir.path()))
    EXPECT_FALSE(contains(e.path().string(), ".tmp.")) << e.path();
}

TEST_F(CliOutputs, ADeviceIsNeverReplaced) {
  // As root, renaming a temporary over /dev/null destroyed the device node.
  const Outcome r = segment(kBody, "/dev/null");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "not a regular file")) << r.err;
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
}

TEST_F(CliOutputs, AResultThatCannotBeWrittenIsAFailure) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  const std::string cmd = "'" + geograd::testing::kGeogradBinary + "' -q classify --json --model '" + kData +
                          "/models/shrec_16.safetensors' '" + kData + "/shrec_16_mini/alien' > /dev/full 2>'" +
                          dir.file("err") + "'";
  const int status = std::system(cmd.c_str());
  EXPECT_EQ(WEXITSTATUS(status), 1) << "a full stdout passed for success";
  EXPECT_TRUE(contains(read_bytes(dir.file("err")), "cannot write the results to standard output"))
      << read_bytes(dir.file("err"));
}

TEST_F(CliOutputs, TrainingLearnsBeforeItStartsThatItCouldNotSave) {
  const Outcome r = run("train --preset shrec_16 --data '" + kData + "/shrec_16_mini' --out '" +
                        dir.file("missing/m.safetensors") + "'");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_TRUE(contains(r.err, "does not exist")) << r.err;
  EXPECT_FALSE(contains(r.err, "epoch")) << "it trained first: " << r.err;
  const Outcome named = run("train --preset shrec_16 --data '" + kData + "/shrec_16_mini' --out '" +
                            dir.file("m.ply") + "'");
  EXPECT_EQ(named.exit_code, 2) << named.err;
}

TEST_F(CliOutputs, FlagsThatWouldWrapOrVanishAreUsageErrors) {
  const std::string train = "train --preset shrec_16 --data '" + kData + "/shrec_16_mini' --out '" +
                            dir.file("m.safetensors") + "' ";
  for (const char* bad : {"--seed -1", "--seed 18446744073709551616", "--seed 1.5", "--lr nan", "--lr 0",
                          "--lr -1", "--epochs 2.5", "--flip-edges nan", "--flip-edges 2", "--ncf 0"}) {
    const Outcome r = run(train + bad);
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.err;
    EXPECT_TRUE(contains(r.err, "usage error")) << bad << ": " << r.err;
  }
  EXPECT_FALSE(fs::exists(dir.file("m.safetensors")));
}

TEST_F(CliOutputs, AbsurdThreadCountsAreCappedWithAWarning) {
  const Outcome r = run("info '" + kData + "/models/shrec_16.safetensors'", "--threads 100000");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.err, "--threads 100000 is more than 4 per core")) << r.err;
}

TEST_F(CliOutputs, ClassNamesFromACheckpointPrintAsOneLine) {
  geograd::models::meshcnn::MeshModel model =
      geograd::models::meshcnn::load_model(kData + "/models/shrec_16.safetensors");
  for (std::string& name : model.class_names) name = "bad\nname\x1b[2J";
  geograd::models::meshcnn::save_model(dir.file("hostile.safetensors"), model);
  const Outcome r = run("classify --top 1 --model '" + dir.file("hostile.safetensors") + "' '" + kData +
                        "/shrec_16_mini/alien/test/T124.obj'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "bad\\nname?[2J")) << r.out;
  EXPECT_FALSE(contains(r.out, "\x1b")) << "a terminal escape reached the screen";
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
}

TEST_F(CliOutputs, AMeshFarBelowTheModelsResolutionIsClassifiedWithAWarning) {
  geograd::testing::write_bytes(dir.file("tri.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const std::string args = "classify --model '" + kData + "/models/shrec_16.safetensors' '" + dir.file("tri.obj") + "'";
  const Outcome text = run(args);
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_TRUE(contains(text.err, "tri.obj: 3 edges, under half the model's input size of 750")) << text.err;
  const Outcome json = run(args + " --json -q");
  ASSERT_EQ(json.exit_code, 0) << json.err;
  const std::string warning = nlohmann::json::parse(json.out)[0]["warnings"][0];
  EXPECT_TRUE(contains(warning, "3 edges")) << json.out;
  // A mesh of the model's own resolution gets none.
  const Outcome usual = run("classify --model '" + kData + "/models/shrec_16.safetensors' '" + kData +
                            "/shrec_16_mini/alien/test/T124.obj'");
  EXPECT_EQ(usual.err, "") << usual.err;
}

TEST_F(CliOutputs, KeepGoingClassifiesWhatItCanAndNamesTheRest) {
  const std::string meshes = dir.file("meshes");
  fs::create_directories(meshes);
  fs::copy_file(kData + "/shrec_16_mini/alien/test/T124.obj", meshes + "/a_good.obj");
  geograd::testing::write_bytes(meshes + "/b_broken.obj", "v 0 0 0\nf 1 2 3\n");
  fs::create_symlink("c_loop.obj", meshes + "/c_loop.obj");  // a link to itself
  const std::string args = "classify --model '" + kData + "/models/shrec_16.safetensors' '" + meshes + "'";
  // Without --keep-going the first bad file stops the command, naming it.
  const Outcome stop = run(args);
  EXPECT_EQ(stop.exit_code, 1) << stop.err;
  EXPECT_TRUE(contains(stop.err, "b_broken.obj")) << stop.err;
  const Outcome text = run(args + " --keep-going");
  EXPECT_EQ(text.exit_code, 1) << text.err;
  EXPECT_TRUE(contains(text.out, "a_good.obj: ")) << text.out;
  EXPECT_TRUE(contains(text.err, "b_broken.obj")) << text.err;
  EXPECT_TRUE(contains(text.err, "c_loop.obj")) << text.err;
  EXPECT_TRUE(contains(text.err, "2 of 3 files could not be classified")) << text.err;
  const Outcome json = run(args + " --keep-going --json -q");
  EXPECT_EQ(json.exit_code, 1) << json.err;
  const nlohmann::json arr = nlohmann::json::parse(json.out);
  ASSERT_EQ(arr.size(), 3u);
  EXPECT_TRUE(arr[0].contains("class"));
  EXPECT_TRUE(contains(arr[1]["error"].get<std::string>(), "b_broken.obj")) << arr[1];
  EXPECT_TRUE(contains(arr[2]["error"].get<std::string>(), "c_loop.obj")) << arr[2];
}
