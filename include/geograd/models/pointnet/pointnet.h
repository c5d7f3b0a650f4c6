#pragma once
// PointNet (Qi et al., CVPR 2017), TF reference form, channels-last.
//   PointNetClassifier: input T-Net(3) -> xyz . T (extra features appended after
//     the transform) -> shared MLP 64, 64 -> feature T-Net(64) -> MLP 64, 128, 1024
//     -> max over points -> FC 512, 256 (BN, ReLU, dropout p) -> classes.
//     3,480,049 parameters for 40 classes with both T-Nets.
//   PointNetSegmenter (part segmentation): input T-Net(3) -> MLP 64, 128, 128
//     (each output kept) -> feature T-Net(128) -> MLP 512, 2048 -> max -> global
//     feature (+ one-hot category) tiled to every point, concatenated with the five
//     per-point outputs -> 256, 256 (dropout p after each), 128 -> classes per point.
// auxiliary_loss() = regularizer_weight * orthogonality_loss(feature transform) of
// the last forward() (undefined without the feature T-Net).
#include <memory>

#include "geograd/models/pointcloud/config.h"
#include "geograd/models/pointcloud/network.h"
#include "geograd/models/pointnet/tnet.h"

namespace geograd::models::pointnet {

using pointcloud::PointBatch;
using pointcloud::PointModelConfig;

// Layer widths beyond the config: the reference's by default (small ones keep the
// golden test's files small).
struct PointNetWidths {
  // Classifier: the MLP before the feature transform, the one after it (its last
  // width is the global feature), the FC head before the classes.
  std::vector<int64_t> mlp1{64, 64}, mlp2{64, 128, 1024}, head{512, 256};
  // Segmenter: the five per-point layers (the feature transform follows the third;
  // the last, max-pooled, is the global feature), the head (dropout after each
  // layer), the tail before the classes.
  std::vector<int64_t> seg_layers{64, 128, 128, 512, 2048}, seg_head{256, 256}, seg_tail{128};
};

// Beyond the config: the input T-Net can be left out (the "vanilla" PointNet).
struct PointNetOptions {
  bool input_transform = true;
  TNetOptions tnet;  // widths of both T-Nets
  PointNetWidths widths;
};

class PointNetClassifier : public pointcloud::PointNetwork {
 public:
  explicit PointNetClassifier(const PointModelConfig& config, const PointNetOptions& options = {});
  Tensor forward(const PointBatch& batch) override;  // (B, num_classes)
  Tensor auxiliary_loss() const override { return aux_; }
  const PointModelConfig& config() const { return config_; }
  // The transforms of the last forward(): (B, 3, 3) and (B, 64, 64) (mlp1's last
  // width), or undefined.
  Tensor input_transform, feature_transform;

 private:
  PointModelConfig config_;
  std::shared_ptr<TNet> input_tnet_, feature_tnet_;
  std::shared_ptr<nn::MLP> mlp1_, mlp2_, head_;
  Tensor aux_;
};

class PointNetSegmenter : public pointcloud::PointNetwork {
 public:
  explicit PointNetSegmenter(const PointModelConfig& config, const PointNetOptions& options = {});
  Tensor forward(const PointBatch& batch) override;  // (B, N, num_classes)
  Tensor auxiliary_loss() const override { return aux_; }
  const PointModelConfig& config() const { return config_; }
  // (B, 3, 3), (B, 128, 128) (the third layer's width) of the last forward()
  Tensor input_transform, feature_transform;

 private:
  PointModelConfig config_;
  std::shared_ptr<TNet> input_tnet_, feature_tnet_;
  std::vector<std::shared_ptr<nn::MLP>> convs_;  // widths.seg_layers
  std::shared_ptr<nn::MLP> head_, tail_;         // widths.seg_head (with dropout), widths.seg_tail
  std::shared_ptr<nn::Linear> out_;
  Tensor aux_;
};

}  // namespace geograd::models::pointnet
