#pragma once
// PointModelConfig as JSON text (what a checkpoint's "config" metadata holds).
#include <string>
#include <vector>

#include "geograd/models/pointcloud/config.h"

namespace geograd::models::pointcloud {

std::string to_json(const PointModelConfig& config);
// Throws geograd::Error naming the missing or bad field.
PointModelConfig config_from_json(const std::string& json);

// The model family of an architecture name: "dgcnn", "pointnet" or "pointnet2";
// throws geograd::Error for a name no family has.
std::string architecture_family(const std::string& architecture);
// The architecture names a point-model checkpoint may hold.
const std::vector<std::string>& point_architectures();
bool is_point_architecture(const std::string& architecture);

// The task as point-model checkpoints write it: "cls" or "seg" (parse_task_code
// throws geograd::Error for anything else).
const char* task_code(Task task);
Task parse_task_code(const std::string& code);

}  // namespace geograd::models::pointcloud
