// Golden test of a whole MeshCNN classifier against the reference implementation
// itself (tests/golden/make_meshcnn_net_goldens.py ran ranahanocka/MeshCNN's
// MeshConvNet in float32 on two SHREC meshes, training mode): geograd prepares
// the same meshes, computes the same input features, and with the same weights
// reproduces the logits, the loss, every parameter gradient and the BatchNorm
// running statistics through two MResConv + GroupNorm + MeshPool levels.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "geograd/mesh/meshcnn_prepare.h"
#include "geograd/models/meshcnn/networks.h"
#include "geograd/ops/loss.h"
#include "golden/golden_util.h"

using namespace geograd;
using models::meshcnn::NetConfig;

TEST(MeshcnnNetGolden, ClassifierStepMatchesReference) {
  const io::TensorFile file = golden::read_golden("meshcnn_classifier.safetensors");
  const auto json = nlohmann::json::parse(file.metadata.at("config"));
  NetConfig config;
  config.ninput_edges = json["ninput_edges"];
  config.ncf = json["ncf"].get<std::vector<int64_t>>();
  config.pool_res = json["pool_res"].get<std::vector<int64_t>>();
  config.resblocks = json["resblocks"];
  config.num_groups = json["num_groups"];
  config.fc_n = json["fc_n"];
  config.nclasses = json["nclasses"];

  std::vector<mesh::MeshTopology> meshes;
  std::vector<double> features;
  for (const std::string rel : nlohmann::json::parse(file.metadata.at("meshes"))) {
    const std::string path = std::string(GEOGRAD_SHARED_DATA) + "/" + rel;
    if (!std::filesystem::exists(path)) GTEST_SKIP() << "shared data not found: " << path;
    const mesh::PreparedMesh prepared = mesh::prepare_mesh(path);
    meshes.push_back(mesh::make_topology(prepared.mesh));
    features.insert(features.end(), prepared.features.begin(), prepared.features.end());
  }
  const Tensor& x_ref = file.tensors.at("x");
  // Our parity-mode features are the reference's input (float32 in the file).
  golden::expect_close(Tensor::from_vector(features, x_ref.shape()), x_ref, 1e-6, "input features");

  auto net = models::meshcnn::make_network(config);
  // Parameters only (the buffers in the file are the values after the step).
  const nn::LoadResult loaded = net->load_state(golden::with_prefix(file, "param."), /*strict=*/false);
  EXPECT_TRUE(loaded.unexpected.empty()) << "the file has parameters the model lacks: " << loaded.unexpected[0];
  EXPECT_EQ(loaded.missing.size(), net->named_buffers().size()) << "a parameter is missing from the file";
  net->train();
  const Tensor logits = net->forward(x_ref, meshes);
  const Tensor loss = cross_entropy(logits, file.tensors.at("labels").to(DType::I32));
  loss.backward();
  // float32 on both sides; the two implementations sum in different orders
  // (measured: at most 3e-6 of each tensor's largest magnitude).
  const double rtol = 1e-5;
  golden::expect_close(logits, file.tensors.at("logits"), rtol, "logits");
  golden::expect_close(loss, file.tensors.at("loss"), rtol, "loss");
  golden::expect_model_matches(*net, file, rtol, "grad.", "buffer.");
}
