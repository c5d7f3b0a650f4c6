#include "geograd/models/pointnet/feature_propagation.h"

#include "geograd/models/pointnet/blocks.h"
#include "geograd/ops/elementwise.h"
#include "geograd/ops/shape.h"
#include "geograd/points/interpolate.h"

namespace geograd::models::pointnet {

FeaturePropagation::FeaturePropagation(int64_t in_channels, const std::vector<int64_t>& widths)
    : in_channels(in_channels) {
  GEOGRAD_CHECK(in_channels > 0 && !widths.empty(), "FeaturePropagation: needs input channels and at least one width");
  mlp = register_module("mlp", shared_mlp(with_input(in_channels, widths)));
  out_channels = widths.back();
}

Tensor FeaturePropagation::forward(const Tensor& fine_xyz, const Tensor& fine_features, const Tensor& coarse_xyz,
                                   const Tensor& coarse_features) {
  GEOGRAD_CHECK_SHAPE(fine_xyz.dim() == 3 && coarse_xyz.dim() == 3 && coarse_features.dim() == 3 &&
                          coarse_features.size(1) == coarse_xyz.size(1),
                      "FeaturePropagation: expected xyz (B, N, 3), (B, M, 3) and coarse features (B, M, C), got ",
                      fine_xyz.shape().str(), ", ", coarse_xyz.shape().str(), ", ", coarse_features.shape().str());
  const int64_t N = fine_xyz.size(1);
  const Tensor carried =
      coarse_xyz.size(1) == 1
          ? coarse_features + Tensor::zeros(Shape{1, N, 1}, coarse_features.dtype())  // one point: copy it
          : points::three_interpolate(fine_xyz, coarse_xyz, coarse_features);
  const Tensor x = fine_features.defined() ? concat({fine_features, carried}, -1) : carried;
  GEOGRAD_CHECK_SHAPE(x.size(-1) == in_channels, "FeaturePropagation: expected ", in_channels,
                      " channels (skip + coarse), got ", x.size(-1));
  return run_mlp(*mlp, x);
}

}  // namespace geograd::models::pointnet
