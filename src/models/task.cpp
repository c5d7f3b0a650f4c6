#include "geograd/models/task.h"

namespace geograd::models {

const char* task_name(Task task) { return task == Task::Segmentation ? "segmentation" : "classification"; }

}  // namespace geograd::models
