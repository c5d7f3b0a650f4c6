#pragma once
// PointNet++ feature propagation (Qi et al. 2017, §3.4), channels-last:
//   fine xyz (B, N, 3), fine skip features (B, N, C1) or undefined,
//   coarse xyz (B, M, 3), coarse features (B, M, C2)
//   -> coarse features carried to the fine points by inverse squared distance
//      weights of the 3 nearest coarse points (copied when M = 1, the group_all
//      level) -> [skip, interpolated] -> unit PointNet (Linear + BN + ReLU per
//      width) -> (B, N, widths.back()). Children: "mlp.<i>.*".
#include <memory>
#include <vector>

#include "geograd/nn/mlp.h"

namespace geograd::models::pointnet {

class FeaturePropagation : public nn::Module {
 public:
  // in_channels = C1 + C2.
  FeaturePropagation(int64_t in_channels, const std::vector<int64_t>& widths);
  Tensor forward(const Tensor& fine_xyz, const Tensor& fine_features, const Tensor& coarse_xyz,
                 const Tensor& coarse_features);

  int64_t in_channels, out_channels;
  std::shared_ptr<nn::MLP> mlp;
};

}  // namespace geograd::models::pointnet
