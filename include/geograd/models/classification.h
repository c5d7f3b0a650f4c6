#pragma once
// What classifying files means for every model family: load each input (in
// parallel), then one result per file from the network's (n, classes)
// probabilities. A file that cannot be loaded stops the whole call (its error,
// the first in path order, rethrown: the loaders' messages name the file), or,
// asked to keep going, becomes a result that holds only that error.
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
  std::string error;  // keep_going: why this file has no result (label -1, nothing else set)
};

// probs: (paths.size(), classes) float32.
std::vector<Classification> classifications(const std::vector<std::string>& paths, const Tensor& probs);

// load(path) -> T (which has `warnings`) for every path, on all threads, then
// predict(std::vector<const T*>) -> probabilities of what loaded.
template <class T, class Load, class Predict>
std::vector<Classification> classify_loaded(const std::vector<std::string>& paths, const Load& load,
                                            const Predict& predict, bool keep_going) {
  const int64_t n = static_cast<int64_t>(paths.size());
  std::vector<T> loaded(n);
  std::vector<std::string> errors(n);
  parallel_for_each(n, [&](int64_t i) {
    try {
      loaded[i] = load(paths[i]);
    } catch (const std::exception& e) {
      if (!keep_going) throw;
      errors[i] = e.what();
    }
  });
  std::vector<std::string> ok_paths;
  std::vector<const T*> ok;
  for (int64_t i = 0; i < n; ++i)
    if (errors[i].empty()) ok_paths.push_back(paths[i]), ok.push_back(&loaded[i]);
  std::vector<Classification> done = ok.empty() ? std::vector<Classification>{} : classifications(ok_paths, predict(ok));
  std::vector<Classification> out(n);
  for (int64_t i = 0, k = 0; i < n; ++i) {
    if (!errors[i].empty()) {
      out[i].path = paths[i], out[i].label = -1, out[i].error = errors[i];
      continue;
    }
    out[i] = std::move(done[k++]);
    out[i].warnings = loaded[i].warnings;
  }
  return out;
}

}  // namespace geograd::models
