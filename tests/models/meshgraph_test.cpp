// The mesh-graph family (GCN / GAT vertex segmenters): the edge-to-vertex label
// rule, features, training on the shipped human_seg subset (the loss falls, resume
// continues bit for bit), checkpoints round-trip, and eval / segment / classify
// through the family seam.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "geograd/core/error.h"
#include "geograd/models/family.h"
#include "geograd/models/meshgraph/data.h"
#include "geograd/models/meshgraph/evaluate.h"
#include "geograd/models/meshgraph/model_file.h"
#include "geograd/models/meshgraph/train.h"
#include "geograd/models/pointcloud/data.h"
#include "geograd/io/labels.h"
#include "geograd/io/mesh_io.h"
#include "io/io_test_util.h"

using namespace geograd;
using namespace geograd::models;
using namespace geograd::models::meshgraph;
using geograd::testing::ScratchDir;

namespace {

const std::string kMini = std::string(GEOGRAD_REPO_DATA) + "/human_seg_mini";

// A small network on the 12 + 4 shipped human_seg meshes, unrotated, into dir/seg.safetensors.
TrainRequest mini_request(const ScratchDir& dir, const std::string& preset, int epochs) {
  TrainRequest r;
  r.preset = preset;
  r.data_dir = kMini;
  r.out_path = dir.file("seg.safetensors");
  r.epochs = epochs;
  r.batch_size = 4;
  r.lr = 0.01;
  r.seed = 5;
  r.quiet = true;
  r.options["width"] = int64_t{16};
  r.options["blocks"] = int64_t{2};
  r.options["rotate"] = std::string("none");
  return r;
}

}  // namespace

TEST(MeshGraphData, VertexTakesTheMostCommonLabelOfItsEdgesTiesToTheSmallest) {
  // Vertex 0: edges labelled 2, 1, 2 -> 2; vertex 1: 2, 0 -> tie -> 0;
  // vertex 2: 1, 0 -> 0; vertex 3: 2 -> 2; vertex 4: no edge -> none.
  const std::vector<int32_t> edges = {0, 1, 0, 2, 0, 3, 1, 2};
  const std::vector<int32_t> labels = {2, 1, 2, 0};
  EXPECT_EQ(vertex_labels_from_edges(5, edges, labels, 3), (std::vector<int32_t>{2, 0, 0, 2, -1}));
  EXPECT_THROW(vertex_labels_from_edges(5, edges, {1, 2}, 3), Error);
}

TEST(MeshGraphData, NormalsAreUnitAndAreaWeighted) {
  // Two triangles at vertex 0: a large one in z = 0, a small one in x = 0.
  const std::vector<double> v = {0, 0, 0, 4, 0, 0, 0, 4, 0, 0, 0, 1, 0, 1, 0};
  const std::vector<int32_t> f = {0, 1, 2, 0, 4, 3};
  const std::vector<float> n = vertex_normals(v, f);
  // Vertex 0: 16 z (twice the area 8) + 1 x (twice the area 0.5), normalised.
  EXPECT_NEAR(n[0], 1 / std::sqrt(257.0), 1e-6);
  EXPECT_NEAR(n[2], 16 / std::sqrt(257.0), 1e-6);
  EXPECT_NEAR(n[5], 1.0, 1e-6);   // vertex 1: only the z = 0 triangle
  EXPECT_NEAR(n[9], 1.0, 1e-6);   // vertex 3: only the x = 0 one
}

TEST(MeshGraphData, LabelledMeshKeepsMeshCnnsFacesAndFaceLabels) {
  const Dataset listing = list_segmentation(kMini, "test");
  MeshGraphConfig c = find_meshgraph_preset("gcn-seg").config;
  const MeshGraphExample ex = load_labelled_mesh_graph(listing.samples[0], listing, c);
  ASSERT_EQ(ex.xyz.size(), ex.vertices.size());
  ASSERT_EQ(ex.face_labels.size() * 3, ex.faces.size());
  ASSERT_EQ(static_cast<int64_t>(ex.vertex_labels.size()), ex.num_vertices());
  EXPECT_EQ(ex.op.num_nodes(), ex.num_vertices());
  // The face labels are the point families' (MeshCNN's face metric) on the same faces.
  const io::TriangleSoup soup = io::read_mesh(listing.samples[0].path);
  std::vector<int32_t> kept;
  const std::vector<int32_t> reference = pointcloud::face_labels_from_edges(
      soup.source, soup.vertices, soup.faces, io::read_eseg(listing.samples[0].seg_path, listing.label_offset, 8), kept);
  EXPECT_EQ(kept, ex.faces);
  EXPECT_EQ(reference, ex.face_labels);
  // Every vertex of a face is labelled, with a label in range, and in the unit sphere.
  double radius = 0;
  for (int64_t v = 0; v < ex.num_vertices(); ++v) {
    EXPECT_GE(ex.vertex_labels[v], 0);
    EXPECT_LT(ex.vertex_labels[v], 8);
    radius = std::max(radius, double(std::hypot(ex.xyz[3 * v], ex.xyz[3 * v + 1], ex.xyz[3 * v + 2])));
  }
  EXPECT_NEAR(radius, 1.0, 1e-5);
}

TEST(MeshGraphTrain, LossFallsOnTheHumanSegSubsetAndTheRunsFilesAppear) {
  ScratchDir dir;
  const TrainRequest r = mini_request(dir, "gcn-seg", 6);
  const train::TrainSummary s = train_model(r);
  ASSERT_EQ(s.epochs.size(), 6u);
  EXPECT_LT(s.last().loss, 0.8 * s.epochs.front().loss);
  for (const char* key : {"accuracy", "face_accuracy", "vertex_accuracy"}) {
    ASSERT_TRUE(s.last().test.count(key)) << key;
    EXPECT_GT(s.last().test.at(key), 0) << key;
    EXPECT_LE(s.last().test.at(key), 1) << key;
  }
  EXPECT_EQ(geograd::testing::count_nonempty_lines(train::metrics_path(r.out_path)), 6);
  EXPECT_TRUE(std::filesystem::exists(train::last_checkpoint_path(r.out_path)));
  EXPECT_TRUE(std::filesystem::exists(train::curves_path(r.out_path)));
}

TEST(MeshGraphTrain, GatBlocksTrainToo) {
  ScratchDir dir;
  TrainRequest r = mini_request(dir, "gat-seg", 4);
  r.options["rotate"] = std::string("so3");
  const train::TrainSummary s = train_model(r);
  EXPECT_LT(s.last().loss, s.epochs.front().loss);
  EXPECT_EQ(load_meshgraph_model(r.out_path).config.architecture, "meshgraph_gat");
}

TEST(MeshGraphTrain, ResumeContinuesExactlyWhereTheRunStopped) {
  ScratchDir whole_dir, split_dir;
  TrainRequest whole = mini_request(whole_dir, "gcn-seg", 3);
  whole.options["rotate"] = std::string("so3");  // the augmentation's draws must continue too
  train_model(whole);
  TrainRequest first = whole;
  first.out_path = split_dir.file("seg.safetensors");
  first.stop_after = 1;
  train_model(first);
  TrainRequest rest = first;
  rest.stop_after.reset();
  rest.resume_path = train::last_checkpoint_path(first.out_path);
  const train::TrainSummary s = train_model(rest);
  EXPECT_EQ(s.epochs.size(), 3u);
  const MeshGraphModel a = load_meshgraph_model(train::last_checkpoint_path(whole.out_path));
  const MeshGraphModel b = load_meshgraph_model(train::last_checkpoint_path(first.out_path));
  for (const auto& [name, t] : a.net->state()) {
    const std::vector<double> x = t.to(DType::F64).to_vector<double>(),
                              y = b.net->state().at(name).to(DType::F64).to_vector<double>();
    EXPECT_EQ(x, y) << name;
  }
  // Another configuration cannot resume this run.
  TrainRequest other = rest;
  other.options["width"] = int64_t{8};
  EXPECT_THROW(train_model(other), Error);
}

TEST(MeshGraphModelFile, RoundTripGivesTheSamePredictionsAndMetadata) {
  ScratchDir dir;
  const TrainRequest r = mini_request(dir, "gcn-seg", 1);
  train_model(r);
  MeshGraphModel m = load_meshgraph_model(r.out_path);
  EXPECT_EQ(m.preset, "gcn-seg");
  EXPECT_EQ(m.class_names.size(), 8u);
  EXPECT_EQ(m.config.width, 16);
  EXPECT_EQ(m.config.blocks, 2);
  const Dataset listing = list_segmentation(kMini, "test");
  const MeshGraphExample ex = load_labelled_mesh_graph(listing.samples[1], listing, m.config);
  const std::vector<float> before = predict(*m.net, {&ex}, 1)[0];
  save_meshgraph_model(dir.file("copy.safetensors"), m);
  MeshGraphModel copy = load_meshgraph_model(dir.file("copy.safetensors"));
  EXPECT_EQ(predict(*copy.net, {&ex}, 1)[0], before);
  // A batch of several meshes gives each mesh what it gets alone.
  const MeshGraphExample other = load_labelled_mesh_graph(listing.samples[2], listing, m.config);
  const std::vector<std::vector<float>> both = predict(*m.net, {&other, &ex}, 2);
  ASSERT_EQ(both[1].size(), before.size());
  for (size_t i = 0; i < before.size(); ++i) EXPECT_NEAR(both[1][i], before[i], 1e-5);
  // Another family's checkpoint is refused, naming the file.
  const std::string meshcnn = std::string(GEOGRAD_REPO_DATA) + "/models/human_seg.safetensors";
  EXPECT_THROW(load_meshgraph_model(meshcnn), IoError);
}

TEST(MeshGraphFamily, EvalSegmentAndClassifyThroughTheSeam) {
  ScratchDir dir;
  const TrainRequest r = mini_request(dir, "gcn-seg", 2);
  const train::TrainSummary s = train_model(r);
  const std::unique_ptr<Model> model = load_model(r.out_path);
  EXPECT_EQ(model->task(), Task::Segmentation);
  EvalRequest e;
  e.data_dir = kMini;
  const Evaluation ev = model->evaluate(e);
  EXPECT_EQ(ev.count, 4);
  ASSERT_EQ(ev.metrics.size(), 3u);
  EXPECT_EQ(ev.metrics[0].key, "accuracy");
  EXPECT_EQ(ev.metrics[1].key, "face_accuracy");
  EXPECT_EQ(ev.metrics[2].key, "vertex_accuracy");
  // The best checkpoint's face accuracy is the best epoch's.
  EXPECT_NEAR(ev.metrics[1].value, s.best_accuracy, 1e-9);
  ASSERT_EQ(ev.files.size(), 4u);
  const Segmentation seg = model->segment(kMini + "/test/shrec__1.obj");
  EXPECT_TRUE(seg.is_mesh());
  EXPECT_EQ(seg.face_labels.size() * 3, seg.faces.size());
  for (int32_t l : seg.face_labels) EXPECT_TRUE(l >= 0 && l < 8);
  EXPECT_THROW(model->classify({kMini + "/test/shrec__1.obj"}), Error);
  // Flags of other families are refused by name.
  TrainRequest bad = r;
  bad.options["points"] = int64_t{64};
  EXPECT_THROW(train_model(bad), Error);
}
