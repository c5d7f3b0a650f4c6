#include "geograd/nn/checkpoint.h"

#include <cmath>

#include "geograd/core/error.h"
#include "geograd/io/safetensors.h"

namespace geograd::nn {

void save_checkpoint(const std::string& path, const Module& model, const io::CheckpointInfo& info,
                     const std::map<std::string, Tensor>& optimizer_state) {
  io::save_checkpoint(path, model.state(), info, optimizer_state);
}

int64_t checkpoint_weight_bytes(const std::string& path) {
  int64_t bytes = 0;
  for (const auto& [name, entry] : io::read_safetensors_header(path).tensors)
    bytes += static_cast<int64_t>(entry.end - entry.begin);
  return bytes;
}

io::CheckpointInfo load_checkpoint(const std::string& path, Module& model,
                                   std::map<std::string, Tensor>* optimizer_state) {
  std::map<std::string, Tensor> state;
  io::CheckpointInfo info = io::load_checkpoint(path, state, optimizer_state);
  // Weights that are not numbers would classify with confidence all the same.
  for (const auto& [name, t] : state) {
    if (t.dtype() != DType::F32 && t.dtype() != DType::F64) continue;
    const Tensor values = t.dtype() == DType::F64 ? t : t.to(DType::F64);
    const double* v = values.data<double>();
    for (int64_t i = 0; i < values.numel(); ++i)
      GEOGRAD_CHECK_AS(IoError, std::isfinite(v[i]), path, ": the tensor ", name, " holds ",
                       std::isnan(v[i]) ? "NaN" : "infinite", " values");
  }
  try {
    model.load_state(state, /*strict=*/true);
  } catch (const Error& e) {
    throw IoError(path + ": " + e.what());
  }
  return info;
}

}  // namespace geograd::nn
