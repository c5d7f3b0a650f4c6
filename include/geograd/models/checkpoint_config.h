#pragma once
// The metadata every family's checkpoint carries (architecture, config as JSON,
// class names, preset), and what a loader checks of it before it builds a network
// from it: the config parses and agrees with the metadata beside it. Errors are
// IoErrors naming the file.
#include <map>
#include <string>
#include <vector>

#include "geograd/core/error.h"
#include "geograd/io/checkpoint.h"

namespace geograd::models {

// `base` (what the model was loaded or trained with: seed, extra) with these fields
// set, extra["preset"] = preset, then `extra` added over it.
io::CheckpointInfo checkpoint_info(io::CheckpointInfo base, const std::string& architecture,
                                   const std::string& config_json, const std::vector<std::string>& class_names,
                                   const std::string& preset, const std::map<std::string, std::string>& extra);

// parse(info.config_json), a geograd::Error it throws rethrown as IoError naming `path`.
template <class Parse>
auto parse_checkpoint_config(const std::string& path, const io::CheckpointInfo& info, const Parse& parse) {
  try {
    return parse(info.config_json);
  } catch (const Error& e) {
    throw IoError(path + ": " + e.what());
  }
}

// Throws IoError naming `path` when the config's architecture is not the metadata's,
// or the metadata holds other than one class name per class.
void check_checkpoint_metadata(const std::string& path, const io::CheckpointInfo& info,
                               const std::string& config_architecture, int num_classes);

// The preset a checkpoint was trained with (its extra["preset"]), "" when it does not say.
std::string preset_of(const io::CheckpointInfo& info);

}  // namespace geograd::models
