#include "geograd/nn/checkpoint.h"

#include "geograd/core/error.h"

namespace geograd::nn {

void save_checkpoint(const std::string& path, const Module& model, const io::CheckpointInfo& info,
                     const std::map<std::string, Tensor>& optimizer_state) {
  io::save_checkpoint(path, model.state(), info, optimizer_state);
}

io::CheckpointInfo load_checkpoint(const std::string& path, Module& model,
                                   std::map<std::string, Tensor>* optimizer_state) {
  std::map<std::string, Tensor> state;
  io::CheckpointInfo info = io::load_checkpoint(path, state, optimizer_state);
  try {
    model.load_state(state, /*strict=*/true);
  } catch (const Error& e) {
    throw IoError(path + ": " + e.what());
  }
  return info;
}

}  // namespace geograd::nn
