#pragma once
// A Module as a checkpoint file: its state() in io/checkpoint.h's format.
#include <map>
#include <string>

#include "geograd/io/checkpoint.h"
#include "geograd/nn/module.h"

namespace geograd::nn {

// Writes model.state() and `info`; see io::save_checkpoint.
void save_checkpoint(const std::string& path, const Module& model, const io::CheckpointInfo& info,
                     const std::map<std::string, Tensor>& optimizer_state = {});

// Loads every tensor into `model` (strict: a missing or unexpected tensor, or a
// shape mismatch, throws IoError naming the file and the tensor, and leaves the
// model unchanged) and returns the metadata; `optimizer_state` as in
// io::load_checkpoint.
io::CheckpointInfo load_checkpoint(const std::string& path, Module& model,
                                   std::map<std::string, Tensor>* optimizer_state = nullptr);

}  // namespace geograd::nn
