#pragma once
// What every point-cloud network (DGCNN, PointNet, PointNet++) offers the shared
// training, evaluation and inference code: one batch of clouds in, logits out.
#include "geograd/nn/module.h"

namespace geograd::models::pointcloud {

// One batch of point clouds, channels-last, float32.
struct PointBatch {
  Tensor xyz;       // (B, N, 3) coordinates
  Tensor features;  // (B, N, F) extra per-point channels (e.g. normals) or undefined
  Tensor category;  // (B, num_categories) one-hot object category (part segmentation) or undefined
};

class PointNetwork : public nn::Module {
 public:
  // Classification: (B, num_classes) logits. Segmentation: (B, N, num_classes).
  virtual Tensor forward(const PointBatch& batch) = 0;
  // A term the training loss adds (PointNet's feature-transform regulariser, already
  // weighted), computed by the last forward(); undefined when the network has none.
  virtual Tensor auxiliary_loss() const { return {}; }
};

}  // namespace geograd::models::pointcloud
