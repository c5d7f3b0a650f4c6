#pragma once
// A vertex segmenter as one checkpoint file (io/checkpoint.h): the weights and, in
// the metadata, architecture = config.architecture, config = MeshGraphConfig as
// JSON, class_names, seed, and in extra: preset.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "geograd/io/checkpoint.h"
#include "geograd/models/meshgraph/network.h"

namespace geograd::models::meshgraph {

struct MeshGraphModel {
  std::unique_ptr<VertexSegmenter> net;
  MeshGraphConfig config;
  std::vector<std::string> class_names;
  std::string preset;
  io::CheckpointInfo info;  // as read (seed, version, extra such as the training epoch)
};

void save_meshgraph_model(const std::string& path, const MeshGraphModel& model,
                          const std::map<std::string, std::string>& extra = {},
                          const std::map<std::string, Tensor>& optimizer_state = {});
// Throws geograd::IoError naming the file if it is not such a checkpoint or its
// metadata is inconsistent; optimizer_state receives a training checkpoint's.
MeshGraphModel load_meshgraph_model(const std::string& path, std::map<std::string, Tensor>* optimizer_state = nullptr);

}  // namespace geograd::models::meshgraph
