#pragma once
// A DiffusionNet model as one checkpoint file (io/checkpoint.h): the weights and,
// in the metadata, architecture "diffusionnet", config = ModelConfig as JSON,
// class_names, seed, and in extra: preset.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "geograd/io/checkpoint.h"
#include "geograd/models/diffusionnet/config.h"

namespace geograd::models::diffusionnet {

inline constexpr const char* kArchitecture = "diffusionnet";

struct DiffusionNetModel {
  std::unique_ptr<DiffusionNet> net;
  ModelConfig config;
  std::vector<std::string> class_names;
  std::string preset;
  io::CheckpointInfo info;  // as read (seed, version, extra such as the training epoch)
};

void save_model(const std::string& path, const DiffusionNetModel& model,
                const std::map<std::string, std::string>& extra = {},
                const std::map<std::string, Tensor>& optimizer_state = {});
// Throws geograd::IoError naming the file if it is not a DiffusionNet checkpoint
// or its metadata is inconsistent.
DiffusionNetModel load_model(const std::string& path, std::map<std::string, Tensor>* optimizer_state = nullptr);

}  // namespace geograd::models::diffusionnet
