#pragma once
// PointNet++ networks (Qi et al., NeurIPS 2017) in the configurations of the
// authors' code, channels-last. SA(npoint, radius, nsample, widths):
//   PointNet2Classifier, config.architecture "pointnet2_ssg":
//     SA(512, 0.2, 32, [64,64,128]) -> SA(128, 0.4, 64, [128,128,256])
//     -> SA(all, [256,512,1024]) -> FC 512, 256 (BN, ReLU, dropout p) -> classes.
//   "pointnet2_msg": SA1 512 centres, radii 0.1/0.2/0.4, nsample 16/32/128, widths
//     [32,32,64]/[64,64,128]/[64,96,128] (320 ch); SA2 128 centres, radii 0.2/0.4/0.8,
//     nsample 32/64/128, widths [64,64,128]/[128,128,256]/[128,128,256] (640 ch);
//     SA(all, [256,512,1024]); the same head.
//   PointNet2Segmenter (part segmentation SSG): SA(512, 0.2, 64, [64,64,128]),
//     SA(128, 0.4, 64, [128,128,256]), SA(all, [256,512,1024]); FP [256,256],
//     [256,128], [128,128,128], the last with the level-0 skip [one-hot category
//     (if num_categories > 0), xyz, features]; Linear 128 (BN, ReLU, dropout p)
//     -> classes per point. This is the TF reference's network (charlesq34/pointnet2
//     models/pointnet2_part_seg.py); yanx27's port, whose training recipe the
//     pointnet2-seg preset follows, groups 32 points in SA1 and, without normals,
//     feeds xyz twice into the last FP.
// Extra per-point features (config.input_features, e.g. normals) enter SA1 beside
// the local xyz. The centre counts 512 / 128 scale down with config.num_points
// below 1024 (scaled_npoint); a cloud with fewer points than centres is an error.
#include <memory>

#include "geograd/models/pointnet/feature_propagation.h"
#include "geograd/models/pointnet/set_abstraction.h"
#include "geograd/models/pointcloud/config.h"
#include "geograd/models/pointcloud/network.h"
#include "geograd/nn/linear.h"

namespace geograd::models::pointnet {

// Layer widths beyond the config: the reference's by default (small ones keep the
// golden test's files small). The SSG set abstractions' shared MLPs (MSG has its
// own, fixed), the classifier's FC head, the segmenter's feature propagations and
// head.
struct PointNet2Widths {
  std::vector<int64_t> sa1{64, 64, 128}, sa2{128, 128, 256}, sa3{256, 512, 1024}, head{512, 256};
  std::vector<int64_t> fp3{256, 256}, fp2{256, 128}, fp1{128, 128, 128}, seg_head{128};
};

class PointNet2Classifier : public pointcloud::PointNetwork {
 public:
  explicit PointNet2Classifier(const pointcloud::PointModelConfig& config, const PointNet2Widths& widths = {});
  Tensor forward(const pointcloud::PointBatch& batch) override;  // (B, num_classes)
  const pointcloud::PointModelConfig& config() const { return config_; }

 private:
  pointcloud::PointModelConfig config_;
  std::shared_ptr<SetAbstraction> sa1_, sa2_, sa3_;
  std::shared_ptr<nn::MLP> head_;
};

class PointNet2Segmenter : public pointcloud::PointNetwork {
 public:
  explicit PointNet2Segmenter(const pointcloud::PointModelConfig& config, const PointNet2Widths& widths = {});
  Tensor forward(const pointcloud::PointBatch& batch) override;  // (B, N, num_classes)
  const pointcloud::PointModelConfig& config() const { return config_; }

 private:
  pointcloud::PointModelConfig config_;
  std::shared_ptr<SetAbstraction> sa1_, sa2_, sa3_;
  std::shared_ptr<FeaturePropagation> fp3_, fp2_, fp1_;
  std::shared_ptr<nn::MLP> head_;
  std::shared_ptr<nn::Linear> out_;
};

}  // namespace geograd::models::pointnet
