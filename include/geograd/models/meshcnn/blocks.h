#pragma once
// MeshCNN's building blocks as modules, with the reference's structure and
// parameter names (models/networks.py), channels-last (B, E, C):
//   MeshConvLayer  weight (O, 5C) [+ bias (O)]: the fused ops::MeshConv
//   MResConv       conv0 -> skips x [ReLU -> bn_i (BatchNorm) -> conv_i] -> + conv0 -> ReLU
//                  (the classifier's residual block; its convs have no bias)
//   DownConv       conv1 -> IN -> ReLU -> blocks x [conv2.j -> IN -> + x1 -> ReLU]
//   UpConv         up_conv -> [unpool, concat skip: done by the caller] -> the DownConv body
// IN is instance norm without affine, per mesh and channel over all rows, padding
// included, as the reference's InstanceNorm2d over padded edges.
// Initialisation is the reference's init_weights(normal, 0.02): conv weights
// N(0, 0.02), conv biases 0, BatchNorm weights N(1, 0.02) and biases 0.
#include <memory>

#include "geograd/nn/container.h"
#include "geograd/nn/norm.h"

namespace geograd::models::meshcnn {

class MeshConvLayer : public nn::Module {
 public:
  MeshConvLayer(int64_t in_channels, int64_t out_channels, bool bias);
  // x: (B, E, C); gemm: (B, E, 4) int32 -> (B, E, O)
  Tensor forward(const Tensor& x, const Tensor& gemm) const;
  Tensor weight, bias;
};

class MResConv : public nn::Module {
 public:
  MResConv(int64_t in_channels, int64_t out_channels, int skips);
  Tensor forward(const Tensor& x, const Tensor& gemm) const;

 private:
  std::shared_ptr<MeshConvLayer> conv0_;
  std::vector<std::shared_ptr<nn::BatchNorm>> bn_;
  std::vector<std::shared_ptr<MeshConvLayer>> conv_;
};

// conv1 -> IN -> ReLU -> blocks x [conv2.j -> IN -> + x1 -> ReLU]: the reference's
// DownConv (before its pool), and the fine-level part of UpConv.
class DownConv : public nn::Module {
 public:
  DownConv(int64_t in_channels, int64_t out_channels, int blocks);
  Tensor forward(const Tensor& x, const Tensor& gemm) const;

 private:
  std::shared_ptr<MeshConvLayer> conv1_;
  std::shared_ptr<nn::ModuleList> conv2_;
};

// up_conv at the coarse level; then, after the caller's unpool and skip concat,
// the DownConv body (conv1 reads 2 * out_channels when a skip is concatenated).
class UpConv : public DownConv {
 public:
  UpConv(int64_t in_channels, int64_t out_channels, int blocks, bool transfer_data);
  Tensor up(const Tensor& x, const Tensor& gemm) const { return up_conv_->forward(x, gemm); }

 private:
  std::shared_ptr<MeshConvLayer> up_conv_;
};

}  // namespace geograd::models::meshcnn
