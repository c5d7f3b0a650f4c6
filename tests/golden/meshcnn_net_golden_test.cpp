// Golden tests of whole MeshCNN networks against the reference implementation
// itself (tests/golden/make_meshcnn_net_goldens.py ran ranahanocka/MeshCNN's
// MeshConvNet and MeshEncoderDecoder in float64, training mode, on real SHREC and
// human_seg meshes): geograd prepares the same meshes, computes the same input
// features, and with the same weights reproduces the logits, the loss, every
// parameter gradient and the norm running statistics — through two MResConv +
// GroupNorm + MeshPool levels (classifier) and a three-level U-Net with pooling,
// unpooling and skips (segmenter).
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "geograd/mesh/meshcnn_prepare.h"
#include "geograd/models/meshcnn/networks.h"
#include "geograd/ops/loss.h"
#include "golden/golden_util.h"

using namespace geograd;
using models::meshcnn::NetConfig;

namespace {

NetConfig config_of(const io::TensorFile& file, const std::string& name) {
  const auto json = nlohmann::json::parse(file.metadata.at("config"));
  NetConfig c;
  c.task = name == "segmenter" ? models::Task::Segmentation : models::Task::Classification;
  c.ninput_edges = json["ninput_edges"];
  c.ncf = json["ncf"].get<std::vector<int64_t>>();
  c.pool_res = json["pool_res"].get<std::vector<int64_t>>();
  c.resblocks = json["resblocks"];
  c.num_groups = json.value("num_groups", c.num_groups);
  c.fc_n = json.value("fc_n", c.fc_n);
  c.nclasses = json["nclasses"];
  return c;
}

class MeshcnnNetGolden : public ::testing::TestWithParam<std::string> {};

}  // namespace

TEST_P(MeshcnnNetGolden, TrainingStepMatchesReference) {
  const io::TensorFile file = golden::read_golden("meshcnn_" + GetParam() + ".safetensors");
  const NetConfig config = config_of(file, GetParam());
  const Tensor& x_ref = file.tensors.at("x");
  const int64_t B = x_ref.size(0), E = config.ninput_edges;

  std::vector<mesh::MeshTopology> meshes;
  std::vector<double> features(static_cast<size_t>(B * E * 5), 0.0);
  for (const std::string rel : nlohmann::json::parse(file.metadata.at("meshes"))) {
    const std::string path = std::string(GEOGRAD_SHARED_DATA) + "/" + rel;
    if (!std::filesystem::exists(path)) GTEST_SKIP() << "shared data not found: " << path;
    const mesh::PreparedMesh prepared = mesh::prepare_mesh(path);
    std::copy(prepared.features.begin(), prepared.features.end(), features.begin() + meshes.size() * E * 5);
    meshes.push_back(mesh::make_topology(prepared.mesh));
  }
  // Our parity-mode features are the reference's input (computed in float32 by
  // both: they agree to float32 rounding).
  golden::expect_close(Tensor::from_vector(features, x_ref.shape()), x_ref, golden::Judge{1e-6}, "input features");

  auto net = models::meshcnn::make_network(config);
  net->to(DType::F64);
  // Parameters only (the buffers in the file are the values after the step).
  const nn::LoadResult loaded = net->load_state(golden::with_prefix(file, "param."), /*strict=*/false);
  EXPECT_TRUE(loaded.unexpected.empty()) << "the file has parameters the model lacks: " << loaded.unexpected[0];
  EXPECT_EQ(loaded.missing.size(), net->named_buffers().size()) << "a parameter is missing from the file";
  net->train();
  const Tensor logits = net->forward(x_ref, meshes);
  CrossEntropyOptions ce;
  ce.ignore_index = -1;
  const Tensor loss = cross_entropy(logits, file.tensors.at("labels").to(DType::I32), ce);
  loss.backward();
  // float64 on both sides. In float32 the U-Net's gradients are ill-conditioned
  // (the reference in float32 against itself in float64: 1e-2 of their largest
  // magnitude), so only an implementation summing in PyTorch's exact order would
  // match there; in float64 they agree to better than 1e-12.
  const golden::Judge rtol{1e-10};
  golden::expect_close(logits, file.tensors.at("logits"), rtol, "logits");
  golden::expect_close(loss, file.tensors.at("loss"), rtol, "loss");
  golden::expect_model_matches(*net, file, rtol, "grad.", "buffer.");
}

INSTANTIATE_TEST_SUITE_P(Reference, MeshcnnNetGolden, ::testing::Values("classifier", "segmenter"));
