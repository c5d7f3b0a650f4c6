#include "geograd/models/classification.h"

#include <algorithm>
#include <filesystem>

namespace geograd::models {

std::vector<std::string> collect_files(const std::vector<std::string>& inputs,
                                       const std::function<bool(const std::string&)>& wanted, const std::string& kinds) {
  namespace fs = std::filesystem;
  std::vector<std::string> out;
  for (const std::string& in : inputs) {
    GEOGRAD_CHECK_AS(IoError, fs::exists(in), in, ": no such file or directory");
    if (!fs::is_directory(in)) {
      out.push_back(in);
      continue;
    }
    std::vector<std::string> found;
    for (const auto& entry : fs::recursive_directory_iterator(in))
      if (entry.is_regular_file() && wanted(entry.path().string())) found.push_back(entry.path().string());
    GEOGRAD_CHECK_AS(IoError, !found.empty(), in, ": no ", kinds, " in this directory");
    std::sort(found.begin(), found.end());
    out.insert(out.end(), found.begin(), found.end());
  }
  return out;
}

std::vector<Classification> classifications(const std::vector<std::string>& paths, const Tensor& probs) {
  GEOGRAD_CHECK_SHAPE(probs.dim() == 2 && probs.size(0) == static_cast<int64_t>(paths.size()),
                      "classifications: ", paths.size(), " files but probabilities of shape ", probs.shape().str());
  const int64_t classes = probs.size(1);
  std::vector<Classification> out(paths.size());
  for (size_t i = 0; i < paths.size(); ++i) {
    const float* p = probs.data<float>() + static_cast<int64_t>(i) * classes;
    out[i].path = paths[i];
    out[i].probabilities.assign(p, p + classes);
    out[i].label = static_cast<int32_t>(std::max_element(p, p + classes) - p);
  }
  return out;
}

}  // namespace geograd::models
