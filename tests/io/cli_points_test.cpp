// `geograd` with point models, run as a user would: train / classify / segment /
// eval / sample on small data, the files they write, and exit codes for bad input.
// Needs the geograd target built (GEOGRAD_BINARY_DIR/apps/geograd).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "geograd/io/mesh_io.h"
#include "geograd/io/safetensors.h"
#include "geograd/models/pointcloud/data.h"
#include "geograd/models/pointcloud/model_file.h"
#include "io/cli_fixture.h"
#include "models/points_test_data.h"

using namespace geograd;
using geograd::testing::contains;
using geograd::testing::Outcome;
using geograd::testing::read_bytes;
using geograd::testing::write_bytes;

namespace {

const std::string kShrec = std::string(GEOGRAD_REPO_DATA) + "/shrec_16_mini";
const std::string kHuman = std::string(GEOGRAD_REPO_DATA) + "/human_seg_mini";
const std::string kQuads = std::string(GEOGRAD_TEST_DATA) + "/mesh/cube_quads.off";

class CliPoints : public geograd::testing::CliFixture {
 protected:
  Outcome geograd(const std::string& args) { return run(args, "--threads 1"); }
  // A PointNet classifier trained for one epoch on the toy clouds.
  std::string toy_model() {
    geograd::testing::write_toy_dataset(dir.path() / "toy", 8, 4, 48);
    const std::string model = dir.file("toy.safetensors");
    const Outcome r = geograd("-q train --preset pointnet-cls --data '" + toy() + "' --out '" + model +
                              "' --epochs 1 --batch 4 --points 32 --seed 3 --rotate so3 --json");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["epochs"], 1);
    EXPECT_TRUE(j.contains("final_mean_class_accuracy")) << r.out;
    return model;
  }
  std::string toy() const { return (dir.path() / "toy").string(); }
};

}  // namespace

TEST_F(CliPoints, TrainThenClassifyAndEvalAClassifier) {
  const std::string model = toy_model();
  EXPECT_TRUE(std::filesystem::exists(dir.file("toy.last.safetensors")));
  EXPECT_TRUE(std::filesystem::exists(dir.file("toy.metrics.jsonl")));

  const Outcome c = geograd("classify --model '" + model + "' '" + toy() + "/line/test' --json");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const nlohmann::json arr = nlohmann::json::parse(c.out);
  ASSERT_EQ(arr.size(), 4u);
  EXPECT_EQ(arr[0]["probabilities"].size(), 2u);
  EXPECT_TRUE(arr[0]["class"] == "disc" || arr[0]["class"] == "line");
  const Outcome text = geograd("classify --model '" + model + "' '" + toy() + "/disc/test/disc_0.xyz'");
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_TRUE(contains(text.out, "disc_0.xyz: ")) << text.out;
  // A mesh read as points: what reading it repaired is named on stderr.
  const Outcome quads = geograd("classify --model '" + model + "' '" + kQuads + "'");
  ASSERT_EQ(quads.exit_code, 0) << quads.err;
  EXPECT_TRUE(contains(quads.err, "geograd: warning: " + kQuads + ": 6 faces with more than 3 corners")) << quads.err;
  // A cloud whose points are mostly in one spot, a few far away: the model sees a
  // dot. Classified, with a warning on stderr and in the JSON.
  std::string dot;
  for (int i = 0; i < 30; ++i) dot += "0.00" + std::to_string(i % 10) + " 0.00" + std::to_string(i / 10) + " 0\n";
  dot += "3 0 0\n0 3 0\n";
  write_bytes(dir.file("dot.xyz"), dot);
  const Outcome d = geograd("classify --model '" + model + "' '" + dir.file("dot.xyz") + "'");
  ASSERT_EQ(d.exit_code, 0) << d.err;
  EXPECT_TRUE(contains(d.err, "geograd: warning: " + dir.file("dot.xyz") + ": half of its points lie within")) << d.err;
  const Outcome dj = geograd("-q classify --model '" + model + "' '" + dir.file("dot.xyz") + "' '" + toy() +
                             "/disc/test/disc_0.xyz' --json");
  ASSERT_EQ(dj.exit_code, 0) << dj.err;
  EXPECT_EQ(dj.err, "");
  const nlohmann::json dots = nlohmann::json::parse(dj.out);
  ASSERT_EQ(dots.size(), 2u);
  ASSERT_EQ(dots[0]["warnings"].size(), 1u) << dj.out;
  EXPECT_TRUE(contains(dots[0]["warnings"][0].get<std::string>(), "shrink to a dot")) << dj.out;
  EXPECT_EQ(dots[1]["warnings"].size(), 0u) << dj.out;

  const Outcome e = geograd("eval --model '" + model + "' --data '" + toy() + "' --json");
  ASSERT_EQ(e.exit_code, 0) << e.err;
  const nlohmann::json j = nlohmann::json::parse(e.out);
  EXPECT_EQ(j["clouds"], 8);
  EXPECT_EQ(j["task"], "classification");
  EXPECT_GE(j["accuracy"].get<double>(), 0.0);
  EXPECT_TRUE(j.contains("mean_class_accuracy"));
  const Outcome et = geograd("eval --model '" + model + "' --data '" + toy() + "' --split train");
  ASSERT_EQ(et.exit_code, 0) << et.err;
  EXPECT_TRUE(contains(et.out, "16 clouds") && contains(et.out, "mean class accuracy")) << et.out;

  // --per-file: each cloud's true class (its folder) and prediction, adding up to the accuracy.
  const Outcome pf = geograd("eval --model '" + model + "' --data '" + toy() + "' --per-file --json");
  ASSERT_EQ(pf.exit_code, 0) << pf.err;
  const nlohmann::json pj = nlohmann::json::parse(pf.out);
  ASSERT_EQ(pj["files"].size(), 8u);
  int right = 0;
  for (const auto& f : pj["files"]) {
    const std::string file = f["file"];
    EXPECT_EQ(f["class"], std::filesystem::path(file).parent_path().parent_path().filename().string()) << file;
    right += f["class"] == f["predicted"];
  }
  EXPECT_DOUBLE_EQ(right / 8.0, pj["accuracy"].get<double>());
  const Outcome pt = geograd("eval --model '" + model + "' --data '" + toy() + "' --per-file");
  ASSERT_EQ(pt.exit_code, 0) << pt.err;
  EXPECT_TRUE(contains(pt.out, "per file:\n") && contains(pt.out, "disc_0.xyz: disc")) << pt.out;
  EXPECT_FALSE(contains(e.out, "\"files\"")) << "without --per-file the JSON stays one summary";
}

TEST_F(CliPoints, StopAfterThenResumeFinishesTheSchedule) {
  geograd::testing::write_toy_dataset(dir.path() / "toy", 4, 2, 32);
  const std::string model = dir.file("r.safetensors");
  const std::string common = "-q train --preset dgcnn-cls --data '" + toy() + "' --out '" + model +
                             "' --epochs 2 --batch 4 --points 16 --k 4 --json";
  const Outcome first = geograd(common + " --stop-after 1");
  ASSERT_EQ(first.exit_code, 0) << first.err;
  EXPECT_EQ(nlohmann::json::parse(first.out)["epochs"], 1);
  const Outcome rest = geograd(common + " --resume '" + dir.file("r.last.safetensors") + "'");
  ASSERT_EQ(rest.exit_code, 0) << rest.err;
  EXPECT_EQ(nlohmann::json::parse(rest.out)["epochs"], 2);
  const Outcome again = geograd(common + " --resume '" + dir.file("r.last.safetensors") + "'");
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_TRUE(contains(again.err, "nothing to train")) << again.err;
}

TEST_F(CliPoints, TrainThenSegmentAndEvalASegmenter) {
  const std::string model = dir.file("seg.safetensors");
  const Outcome t = geograd("-q train --preset pointnet-seg --data '" + kHuman + "' --out '" + model +
                            "' --epochs 1 --batch 6 --points 64");
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_TRUE(contains(t.out, "trained pointnet-seg for 1 epochs")) << t.out;

  const std::string ply = dir.file("human.ply");
  const Outcome s = geograd("segment --model '" + model + "' '" + kHuman + "/test/shrec__1.obj' --out '" + ply +
                            "' --json");
  ASSERT_EQ(s.exit_code, 0) << s.err;
  // A mesh input: the model saw 64 sampled points; every face of the mesh is labelled and coloured.
  const nlohmann::json j = nlohmann::json::parse(s.out);
  const int64_t faces = static_cast<int64_t>(io::read_mesh(kHuman + "/test/shrec__1.obj").faces.size() / 3);
  EXPECT_EQ(j["legend"].size(), 8u);
  EXPECT_EQ(j["model_points"], 64);
  EXPECT_EQ(j["face_labels"].size(), static_cast<size_t>(faces));
  EXPECT_EQ(j["warnings"].size(), 0u);
  int64_t total = 0;
  for (const auto& entry : j["legend"]) total += entry["faces"].get<int64_t>();
  EXPECT_EQ(total, faces);
  const std::string header = read_bytes(ply).substr(0, 400);
  EXPECT_TRUE(contains(header, "element face " + std::to_string(faces) + "\n") &&
              contains(header, "property uchar red\n"))
      << header;
  const std::string points_header = read_bytes(dir.file("human.points.ply")).substr(0, 300);
  EXPECT_EQ(j["points_ply"], dir.file("human.points.ply"));
  EXPECT_TRUE(contains(points_header, "element vertex 64\n") && contains(points_header, "property int label\n"))
      << points_header;
  const Outcome quads = geograd("segment --model '" + model + "' '" + kQuads + "' --out '" + dir.file("q.ply") +
                                "' --json");
  ASSERT_EQ(quads.exit_code, 0) << quads.err;
  const nlohmann::json qj = nlohmann::json::parse(quads.out);
  ASSERT_EQ(qj["warnings"].size(), 1u) << quads.out;
  EXPECT_TRUE(contains(qj["warnings"][0].get<std::string>(), "split into triangles")) << quads.out;
  EXPECT_EQ(qj["face_labels"].size(), 12u);

  // A point-cloud input: all of its 200 points are labelled, though the model takes 64.
  models::pointcloud::CloudOptions o;
  o.num_points = 200;
  geograd::testing::write_xyz(dir.file("cloud.xyz"), models::pointcloud::load_cloud(kHuman + "/test/shrec__10.obj", o).xyz);
  const Outcome sc = geograd("segment --model '" + model + "' '" + dir.file("cloud.xyz") + "' --out '" +
                             dir.file("cloud.ply") + "'");
  ASSERT_EQ(sc.exit_code, 0) << sc.err;
  EXPECT_TRUE(contains(sc.out, "200 points (the model saw 64 points)")) << sc.out;
  const std::string cloud_header = read_bytes(dir.file("cloud.ply")).substr(0, 300);
  EXPECT_TRUE(contains(cloud_header, "element vertex 200\n") && contains(cloud_header, "property int label\n"))
      << cloud_header;

  // Coordinates no unit gives (float bytes of another type, say): segmented, with a warning in the JSON.
  std::string huge;
  for (int i = 0; i < 64; ++i)
    huge += std::to_string(i % 4) + "e20 " + std::to_string(i / 4 % 4) + "e20 " + std::to_string(i / 16) + "e20\n";
  write_bytes(dir.file("huge.xyz"), huge);
  const Outcome sh = geograd("-q segment --model '" + model + "' '" + dir.file("huge.xyz") + "' --out '" +
                             dir.file("huge.ply") + "' --json");
  ASSERT_EQ(sh.exit_code, 0) << sh.err;
  const nlohmann::json hj = nlohmann::json::parse(sh.out);
  ASSERT_EQ(hj["warnings"].size(), 1u) << sh.out;
  EXPECT_TRUE(contains(hj["warnings"][0].get<std::string>(), dir.file("huge.xyz") + ": coordinates up to 3e+20"))
      << sh.out;

  const Outcome e = geograd("eval --model '" + model + "' --data '" + kHuman + "' --json");
  ASSERT_EQ(e.exit_code, 0) << e.err;
  const nlohmann::json ej = nlohmann::json::parse(e.out);
  EXPECT_EQ(ej["clouds"], 4);
  EXPECT_TRUE(ej.contains("miou"));
  EXPECT_LE(ej["miou"].get<double>(), 1.0);
  ASSERT_TRUE(ej.contains("face_accuracy"));  // the clouds come from labelled meshes
  EXPECT_GT(ej["face_accuracy"].get<double>(), 0.0);
  EXPECT_LE(ej["face_accuracy"].get<double>(), 1.0);
  const Outcome text = geograd("eval --model '" + model + "' --data '" + kHuman + "'");
  EXPECT_TRUE(contains(text.out, "face accuracy ")) << text.out;

  // Per file, each cloud's point and face accuracy; the split's are their means.
  const Outcome pf = geograd("eval --model '" + model + "' --data '" + kHuman + "' --per-file --json");
  ASSERT_EQ(pf.exit_code, 0) << pf.err;
  const nlohmann::json pj = nlohmann::json::parse(pf.out);
  ASSERT_EQ(pj["files"].size(), 4u);
  double point = 0, face = 0;
  for (const auto& f : pj["files"]) point += f["accuracy"].get<double>(), face += f["face_accuracy"].get<double>();
  EXPECT_NEAR(point / 4, pj["accuracy"].get<double>(), 1e-12);
  EXPECT_NEAR(face / 4, pj["face_accuracy"].get<double>(), 1e-12);
  const Outcome pt = geograd("eval --model '" + model + "' --data '" + kHuman + "' --per-file");
  EXPECT_TRUE(contains(pt.out, "shrec__1.obj: accuracy ") && contains(pt.out, ", face accuracy ")) << pt.out;
}

TEST_F(CliPoints, NormalsBecomeThreeMoreInputChannels) {
  const std::string model = dir.file("n.safetensors");
  const Outcome t = geograd("-q train --preset pointnet2-seg --data '" + kHuman + "' --out '" + model +
                            "' --epochs 1 --batch 4 --points 128 --normals");
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_EQ(models::pointcloud::load_point_model(model).config.input_features, 3);
  // A mesh gives each sampled point its face's normal; a cloud must bring its own.
  const Outcome mesh = geograd("segment --model '" + model + "' '" + kHuman + "/test/shrec__1.obj' --out '" +
                               dir.file("m.ply") + "'");
  EXPECT_EQ(mesh.exit_code, 0) << mesh.err;
  models::pointcloud::CloudOptions o;
  o.num_points = 128;
  const models::pointcloud::PointExample cloud = models::pointcloud::load_cloud(kHuman + "/test/shrec__10.obj", o);
  geograd::testing::write_xyz(dir.file("bare.xyz"), cloud.xyz);
  const Outcome bare = geograd("segment --model '" + model + "' '" + dir.file("bare.xyz") + "' --out '" +
                               dir.file("b.ply") + "'");
  EXPECT_EQ(bare.exit_code, 1);
  EXPECT_TRUE(contains(bare.err, "bare.xyz: the model takes normals but the file has none")) << bare.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("b.ply")));
  geograd::testing::write_xyz(dir.file("oriented.xyz"), cloud.xyz, cloud.normals);
  const Outcome oriented = geograd("segment --model '" + model + "' '" + dir.file("oriented.xyz") + "' --out '" +
                                   dir.file("o.ply") + "'");
  EXPECT_EQ(oriented.exit_code, 0) << oriented.err;

  // Training on clouds without normals names the first such file; MeshCNN refuses the flag.
  geograd::testing::write_toy_dataset(dir.path() / "toy", 4, 2, 32);
  const Outcome toy_run = geograd("-q train --preset pointnet-cls --data '" + toy() + "' --out '" +
                                  dir.file("t.safetensors") + "' --epochs 1 --points 32 --normals");
  EXPECT_EQ(toy_run.exit_code, 1);
  EXPECT_TRUE(contains(toy_run.err, ".xyz: the model takes normals but the file has none")) << toy_run.err;
  const Outcome mesh_model = geograd("-q train --preset shrec_16 --data '" + kShrec + "' --out '" +
                                     dir.file("s.safetensors") + "' --normals");
  EXPECT_EQ(mesh_model.exit_code, 1);
  EXPECT_TRUE(contains(mesh_model.err, "--normals does not apply")) << mesh_model.err;
}

TEST_F(CliPoints, SampleWritesTheTrainingPointsForPeers) {
  const std::string out = dir.file("shrec.safetensors");
  const Outcome r = geograd("sample --data '" + kShrec + "' --points 128 --seed 3 --out '" + out + "' --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["train"], 96);
  EXPECT_EQ(j["test"], 24);
  const io::TensorFile f = io::read_safetensors(out);
  EXPECT_EQ(f.tensors.at("points").shape(), (Shape{120, 128, 3}));
  EXPECT_EQ(f.tensors.at("normals").shape(), (Shape{120, 128, 3}));
  EXPECT_EQ(f.tensors.at("labels").shape(), (Shape{120}));
  int test = 0;
  for (int32_t s : f.tensors.at("split").to_vector<int32_t>()) test += s;
  EXPECT_EQ(test, 24);
  EXPECT_EQ(nlohmann::json::parse(f.metadata.at("names")).size(), 120u);
  EXPECT_EQ(nlohmann::json::parse(f.metadata.at("classes")).size(), 6u);
  // Exactly the points training sees.
  models::pointcloud::CloudOptions o;
  o.num_points = 128;
  o.seed = 3;
  const auto first = models::list_point_split(kShrec, "train", geograd::models::Task::Classification).samples.front();
  const std::vector<float> expected = models::pointcloud::load_cloud(first.path, o).xyz;
  const float* p = f.tensors.at("points").data<float>();
  EXPECT_TRUE(std::equal(expected.begin(), expected.end(), p));
  // Deterministic.
  ASSERT_EQ(geograd("sample --data '" + kShrec + "' --points 128 --seed 3 --out '" + dir.file("again.safetensors") +
                    "'")
                .exit_code,
            0);
  EXPECT_EQ(read_bytes(out), read_bytes(dir.file("again.safetensors")));

  const Outcome seg = geograd("sample --task seg --data '" + kHuman + "' --points 64 --out '" + dir.file("h.safetensors") +
                              "'");
  ASSERT_EQ(seg.exit_code, 0) << seg.err;
  EXPECT_EQ(io::read_safetensors(dir.file("h.safetensors")).tensors.at("labels").shape(), (Shape{16, 64}));
}

TEST_F(CliPoints, BadInputGetsTheDocumentedExitCodes) {
  const std::string model = toy_model();
  auto fails = [&](const std::string& args, int code, const std::string& part) {
    const Outcome r = geograd(args);
    EXPECT_EQ(r.exit_code, code) << args << "\n" << r.err;
    EXPECT_TRUE(contains(r.err, part)) << args << ": '" << part << "' not in: " << r.err;
    if (code == 1) {
      EXPECT_EQ(r.err.rfind("geograd: error: ", 0), 0u) << r.err;
      EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    }
  };
  const std::string out = " --out '" + dir.file("x.safetensors") + "'";
  fails("train --preset pointnet-cls --data '" + toy() + "'" + out + " --ncf 16", 1, "--ncf does not apply");
  fails("train --preset shrec_16 --data '" + toy() + "'" + out + " --points 64", 1, "--points does not apply");
  fails("train --preset dgcnn-cls --data '" + toy() + "'" + out + " --decay-epochs 2", 1, "--decay-epochs does not apply");
  fails("train --preset pointnet-cls --data '" + toy() + "'" + out + " --slide-verts 0.1", 1, "--slide-verts does not apply");
  fails("train --preset shrec_16 --data '" + toy() + "'" + out + " --flip-edges 1.5", 2, "usage error");
  fails("train --preset shrec_16 --data '" + toy() + "'" + out + " --rotate so3", 1, "--rotate does not apply");
  fails("train --preset pointnet-cls --data '" + toy() + "'" + out + " --rotate sideways", 2, "usage error");
  fails("train --preset nope --data '" + toy() + "'" + out, 1, "dgcnn-cls");
  fails("train --preset dgcnn-cls --data '" + toy() + "'" + out + " --points 32 --k 40", 1, "k = 40");
  fails("train --preset dgcnn-cls --data '" + toy() + "'" + out + " --points 0", 2, "usage error");
  write_bytes(dir.file("nan.xyz"), "0 0 0\n1 nan 0\n");
  fails("classify --model '" + model + "' '" + dir.file("nan.xyz") + "'", 1, "nan.xyz");
  write_bytes(dir.file("few.xyz"), "0 0 0\n1 0 0\n0 1 0\n");
  fails("classify --model '" + model + "' '" + dir.file("few.xyz") + "'", 1, "few.xyz");
  fails("classify --model '" + model + "' '" + dir.file("absent.xyz") + "'", 1, "absent.xyz");
  fails("segment --model '" + model + "' '" + toy() + "/disc/test/disc_0.xyz' --out '" + dir.file("o.ply") + "'", 1,
        "geograd classify");
  fails("eval --model '" + model + "' --data '" + kShrec + "'", 1, "other classes");
  fails("sample --data '" + dir.file("absent") + "' --out '" + dir.file("s.safetensors") + "'", 2, "usage error");
}
