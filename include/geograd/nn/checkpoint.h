#pragma once
// A Module as a checkpoint file: its state() in io/checkpoint.h's format.
#include <map>
#include <string>

#include "geograd/io/checkpoint.h"
#include "geograd/nn/module.h"
#include "geograd/tensor/allocator.h"

namespace geograd::nn {

// The bytes of tensor data in a checkpoint, from its header.
int64_t checkpoint_weight_bytes(const std::string& path);
// What a network may allocate beyond its weights while it is built.
inline constexpr int64_t kBuildSlackBytes = 1 << 20;

// Writes model.state() and `info`; see io::save_checkpoint.
void save_checkpoint(const std::string& path, const Module& model, const io::CheckpointInfo& info,
                     const std::map<std::string, Tensor>& optimizer_state = {});

// Loads every tensor into `model` (strict: a missing or unexpected tensor, or a
// shape mismatch, throws IoError naming the file and the tensor, and leaves the
// model unchanged) and returns the metadata; `optimizer_state` as in
// io::load_checkpoint.
io::CheckpointInfo load_checkpoint(const std::string& path, Module& model,
                                   std::map<std::string, Tensor>* optimizer_state = nullptr);

// Runs build() (which makes the Module a checkpoint's configuration describes)
// with tensor memory bounded by the weights the file holds: a loaded network
// needs no more (twice that, for the initialisers' scratch), so a small file
// whose configuration asks for a huge network is refused (IoError naming it)
// before it takes the memory.
template <class Build>
auto build_for_checkpoint(const std::string& path, const Build& build) {
  const AllocationLimit limit(2 * checkpoint_weight_bytes(path) + kBuildSlackBytes);
  try {
    return build();
  } catch (const AllocationLimitExceeded&) {
    throw IoError(path + ": its configuration describes a network larger than the weights the file holds");
  }
}

}  // namespace geograd::nn
