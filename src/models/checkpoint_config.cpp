#include "geograd/models/checkpoint_config.h"

namespace geograd::models {

io::CheckpointInfo checkpoint_info(io::CheckpointInfo info, const std::string& architecture,
                                   const std::string& config_json, const std::vector<std::string>& class_names,
                                   const std::string& preset, const std::map<std::string, std::string>& extra) {
  info.architecture = architecture;
  info.config_json = config_json;
  info.class_names = class_names;
  info.extra["preset"] = preset;
  for (const auto& [k, v] : extra) info.extra[k] = v;
  return info;
}

void check_checkpoint_metadata(const std::string& path, const io::CheckpointInfo& info,
                               const std::string& config_architecture, int num_classes) {
  GEOGRAD_CHECK_AS(IoError, config_architecture == info.architecture, path, ": the architecture '", info.architecture,
                   "' and the config's '", config_architecture, "' differ");
  GEOGRAD_CHECK_AS(IoError, static_cast<int>(info.class_names.size()) == num_classes, path, ": ",
                   info.class_names.size(), " class names for ", num_classes, " classes");
}

std::string preset_of(const io::CheckpointInfo& info) {
  const auto preset = info.extra.find("preset");
  return preset == info.extra.end() ? "" : preset->second;
}

}  // namespace geograd::models
