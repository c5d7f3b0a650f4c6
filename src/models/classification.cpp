#include "geograd/models/classification.h"

#include <algorithm>

#include "geograd/core/error.h"

namespace geograd::models {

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
