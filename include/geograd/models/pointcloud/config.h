#pragma once
// The configuration of a point-cloud network: which architecture, which task, and
// the sizes the architecture takes. It is stored in a checkpoint's metadata (as
// JSON), so one file rebuilds the network. Presets with the reference recipes
// live in models/pointcloud/presets.h.
#include <string>

#include "geograd/models/task.h"

namespace geograd::models::pointcloud {

struct PointModelConfig {
  std::string architecture;   // "dgcnn", "pointnet", "pointnet2_ssg", "pointnet2_msg"
  Task task = Task::Classification;  // checkpoints say "cls" or "seg" (config_json.h)
  int num_classes = 0;        // classes (cls) or part labels (seg)
  int num_points = 1024;      // points per cloud the network is trained on
  int input_features = 0;     // extra per-point channels beside xyz (3 with normals)
  int num_categories = 0;     // > 0: part segmentation takes a one-hot object category
  int k = 20;                 // DGCNN: neighbours per point, the point itself included
  int emb_dims = 1024;        // DGCNN: width of the embedding after the EdgeConvs
  double dropout = 0.5;       // dropout probability in the classification head
  bool feature_transform = true;  // PointNet: 64x64 feature T-Net (and its regulariser)
  double regularizer_weight = 0.001;  // PointNet: weight of the feature-transform regulariser
};

}  // namespace geograd::models::pointcloud
