#pragma once
// The one place that maps a PointModelConfig to its network class.
#include <functional>
#include <memory>

#include "geograd/models/pointcloud/config.h"
#include "geograd/models/pointcloud/network.h"

namespace geograd::models::pointcloud {

// dgcnn -> DgcnnClassifier / DgcnnSegmenter; pointnet -> PointNetClassifier /
// PointNetSegmenter; pointnet2_ssg / pointnet2_msg -> PointNet2Classifier;
// pointnet2_* seg -> PointNet2Segmenter. Throws geograd::Error for an unknown
// architecture or task.
std::unique_ptr<PointNetwork> make_point_network(const PointModelConfig& config);

// How training and loading build a network (make_point_network unless a caller,
// e.g. a test, supplies its own).
using NetworkBuilder = std::function<std::unique_ptr<PointNetwork>(const PointModelConfig&)>;

}  // namespace geograd::models::pointcloud
