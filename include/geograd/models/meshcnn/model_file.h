#pragma once
// A MeshCNN model as one checkpoint file: the network's weights, its NetConfig,
// the class names and the feature normalisation, so `classify`, `segment` and
// `eval` need nothing else. Architecture name in the metadata: "meshcnn".
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "geograd/io/checkpoint.h"
#include "geograd/mesh/feature_stats.h"
#include "geograd/models/meshcnn/networks.h"

namespace geograd::models::meshcnn {

inline constexpr const char* kArchitecture = "meshcnn";

struct MeshModel {
  std::unique_ptr<MeshNetwork> net;
  mesh::FeatureStats stats;
  std::vector<std::string> class_names;
  io::CheckpointInfo info;  // as read (seed, version, extra such as the training epoch)
};

void save_model(const std::string& path, const MeshModel& model, const std::map<std::string, std::string>& extra = {},
                const std::map<std::string, Tensor>& optimizer_state = {});
// Throws geograd::IoError naming the file if it is not a MeshCNN checkpoint.
// optimizer_state receives the optimiser state a training checkpoint carries.
MeshModel load_model(const std::string& path, std::map<std::string, Tensor>* optimizer_state = nullptr);

}  // namespace geograd::models::meshcnn
