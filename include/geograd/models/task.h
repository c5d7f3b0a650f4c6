#pragma once
// What a model predicts, the same for every family.
#include <string>

namespace geograd::models {

enum class Task {
  Classification,  // one label per input
  Segmentation,    // one label per element of the input (edge, face, point)
};

// "classification" or "segmentation", as `eval --json` prints it.
const char* task_name(Task task);

}  // namespace geograd::models
