#include "geograd/models/meshgraph/model_file.h"

#include <algorithm>

#include "geograd/core/error.h"
#include "geograd/nn/checkpoint.h"

namespace geograd::models::meshgraph {

void save_meshgraph_model(const std::string& path, const MeshGraphModel& model,
                          const std::map<std::string, std::string>& extra,
                          const std::map<std::string, Tensor>& optimizer_state) {
  io::CheckpointInfo info = model.info;
  info.architecture = model.config.architecture;
  info.config_json = to_json(model.config);
  info.class_names = model.class_names;
  info.extra["preset"] = model.preset;
  for (const auto& [k, v] : extra) info.extra[k] = v;
  nn::save_checkpoint(path, *model.net, info, optimizer_state);
}

MeshGraphModel load_meshgraph_model(const std::string& path, std::map<std::string, Tensor>* optimizer_state) {
  const io::CheckpointInfo info = io::read_checkpoint_info(path);
  const std::vector<std::string>& names = meshgraph_architectures();
  GEOGRAD_CHECK_AS(IoError, std::find(names.begin(), names.end(), info.architecture) != names.end(), path,
                   ": not a mesh graph checkpoint (architecture '", info.architecture, "')");
  MeshGraphModel m;
  try {
    m.config = config_from_json(info.config_json);
  } catch (const Error& e) {
    throw IoError(path + ": " + e.what());
  }
  GEOGRAD_CHECK_AS(IoError, m.config.architecture == info.architecture, path, ": the architecture '",
                   info.architecture, "' and the config's '", m.config.architecture, "' differ");
  GEOGRAD_CHECK_AS(IoError, static_cast<int>(info.class_names.size()) == m.config.num_classes, path, ": ",
                   info.class_names.size(), " class names for ", m.config.num_classes, " classes");
  m.net = nn::build_for_checkpoint(path, [&] { return std::make_unique<VertexSegmenter>(m.config); });
  m.info = nn::load_checkpoint(path, *m.net, optimizer_state);
  m.class_names = info.class_names;
  const auto preset = info.extra.find("preset");
  if (preset != info.extra.end()) m.preset = preset->second;
  return m;
}

}  // namespace geograd::models::meshgraph
