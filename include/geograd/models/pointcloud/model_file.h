#pragma once
// A point model as one checkpoint file (io/checkpoint.h): the network's weights
// and, in the metadata, architecture = config.architecture ("dgcnn", "pointnet",
// "pointnet2_ssg", "pointnet2_msg"), config = the PointModelConfig as JSON,
// class_names, seed, and in extra: preset, num_points, task.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "geograd/io/checkpoint.h"
#include "geograd/models/pointcloud/factory.h"

namespace geograd::models::pointcloud {

struct PointModel {
  std::unique_ptr<PointNetwork> net;
  PointModelConfig config;
  std::vector<std::string> class_names;
  std::string preset;
  io::CheckpointInfo info;  // as read (seed, version, extra such as the training epoch)
};

void save_point_model(const std::string& path, const PointModel& model,
                      const std::map<std::string, std::string>& extra = {},
                      const std::map<std::string, Tensor>& optimizer_state = {});
// Throws geograd::IoError naming the file if it is not a point-model checkpoint
// or its metadata is inconsistent. optimizer_state receives a training
// checkpoint's optimiser state.
PointModel load_point_model(const std::string& path, std::map<std::string, Tensor>* optimizer_state = nullptr,
                            const NetworkBuilder& build = make_point_network);

}  // namespace geograd::models::pointcloud
