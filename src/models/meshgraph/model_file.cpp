#include "geograd/models/meshgraph/model_file.h"

#include <algorithm>

#include "geograd/core/error.h"
#include "geograd/models/checkpoint_config.h"
#include "geograd/nn/checkpoint.h"

namespace geograd::models::meshgraph {

void save_meshgraph_model(const std::string& path, const MeshGraphModel& model,
                          const std::map<std::string, std::string>& extra,
                          const std::map<std::string, Tensor>& optimizer_state) {
  nn::save_checkpoint(path, *model.net,
                      checkpoint_info(model.info, model.config.architecture, to_json(model.config),
                                      model.class_names, model.preset, extra),
                      optimizer_state);
}

MeshGraphModel load_meshgraph_model(const std::string& path, std::map<std::string, Tensor>* optimizer_state) {
  const io::CheckpointInfo info = io::read_checkpoint_info(path);
  const std::vector<std::string>& names = meshgraph_architectures();
  GEOGRAD_CHECK_AS(IoError, std::find(names.begin(), names.end(), info.architecture) != names.end(), path,
                   ": not a mesh graph checkpoint (architecture '", info.architecture, "')");
  MeshGraphModel m;
  m.config = parse_checkpoint_config(path, info, config_from_json);
  check_checkpoint_metadata(path, info, m.config.architecture, m.config.num_classes);
  m.net = nn::build_for_checkpoint(path, [&] { return std::make_unique<VertexSegmenter>(m.config); });
  m.info = nn::load_checkpoint(path, *m.net, optimizer_state);
  m.class_names = info.class_names;
  m.preset = preset_of(info);
  return m;
}

}  // namespace geograd::models::meshgraph
