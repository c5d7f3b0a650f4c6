#pragma once
// What an evaluation measured on one file of a split, for per-file reports
// (`geograd eval --per-file`): which meshes a classifier gets wrong, which a
// segmenter labels badly.
#include <cstdint>
#include <string>

namespace geograd::models {

struct FileScore {
  std::string path;
  int32_t truth = -1, predicted = -1;  // classification: the true and the predicted class
  double accuracy = 0;                 // segmentation: the file's share of the split's headline metric
  double face_accuracy = -1;           // segmentation of a mesh: hard per-face accuracy; -1 where not measured
};

}  // namespace geograd::models
