#pragma once
// What classifying files means for every model family: load each input (in
// parallel, the first failure rethrown naming its file), then one result per file
// from the network's (n, classes) probabilities.
#include <cstdint>
#include <string>
#include <vector>

#include "geograd/core/parallel.h"
#include "geograd/tensor/tensor.h"

namespace geograd::models {

struct Classification {
  std::string path;
  int32_t label = 0;                 // argmax
  std::vector<float> probabilities;  // one per class
  std::vector<std::string> warnings;  // what reading the input repaired (e.g. faces dropped as the reference drops them)
};

// load(path) -> T for every path, on all threads; the first failing path's
// exception is rethrown (the loaders' messages name the file).
template <class T, class Load>
std::vector<T> load_all(const std::vector<std::string>& paths, const Load& load) {
  std::vector<T> out(paths.size());
  parallel_for_each(static_cast<int64_t>(paths.size()), [&](int64_t i) { out[i] = load(paths[i]); });
  return out;
}

// probs: (paths.size(), classes) float32.
std::vector<Classification> classifications(const std::vector<std::string>& paths, const Tensor& probs);

}  // namespace geograd::models
