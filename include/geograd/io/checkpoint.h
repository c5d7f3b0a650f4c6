#pragma once
// Checkpoints: a model's state, its tensors by PyTorch state_dict name (e.g.
// "down.0.conv.weight"), in one safetensors file, with everything needed to rebuild
// and run the model in __metadata__. Metadata is a string map, so structured
// values are JSON text:
//   architecture     "meshcnn_cls"
//   config           the architecture's configuration, a JSON object as text
//   class_names      JSON array of strings
//   normalization    JSON object of number arrays, e.g. {"mean": [..], "std": [..]}
//   seed             decimal integer
//   geograd_version  the writer's version (filled in by save_checkpoint)
// Any other metadata is kept in CheckpointInfo::extra, so PyTorch-written files
// and future keys survive a load/save cycle. nn/checkpoint.h saves and loads a
// Module's state this way.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "geograd/tensor/tensor.h"

namespace geograd::io {

struct CheckpointInfo {
  std::string architecture;
  std::string config_json = "{}";
  std::vector<std::string> class_names;
  std::map<std::string, std::vector<double>> normalization;
  uint64_t seed = 0;
  std::string geograd_version;  // as read; save_checkpoint writes the running version
  std::map<std::string, std::string> extra;
};

// Writes `state` (the model's tensors by name) and `info` atomically. Throws IoError
// (e.g. config_json that is not a JSON object, or an `extra` key that shadows one of
// the keys above). `optimizer_state` (optim::Optimizer::state()) is stored beside the
// model under names prefixed "optimizer.", so a resumed run continues where it stopped.
void save_checkpoint(const std::string& path, const std::map<std::string, Tensor>& state,
                     const CheckpointInfo& info, const std::map<std::string, Tensor>& optimizer_state = {});

// Reads the model's tensors into `state` (replacing what it held) and returns the
// metadata. Tensors named "optimizer.*" are not the model's: they go to
// `optimizer_state` (prefix removed) when it is given, and are skipped otherwise.
CheckpointInfo load_checkpoint(const std::string& path, std::map<std::string, Tensor>& state,
                               std::map<std::string, Tensor>* optimizer_state = nullptr);

// The metadata alone (reads only the header).
CheckpointInfo read_checkpoint_info(const std::string& path);

}  // namespace geograd::io
