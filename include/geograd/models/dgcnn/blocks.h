#pragma once
// Building blocks of the DGCNN networks, under the reference's parameter names
// (WangYueFt/dgcnn pytorch/model.py): a 1x1 convolution "convN" is torch's
// nn.Sequential(Conv, BN, LeakyReLU), so its weight is "convN.0.weight", and its
// BatchNorm is registered at the top level as "bnN" (the Sequential holds the
// same module, so a torch state_dict lists it twice: see from_torch_state).
#include <map>
#include <memory>
#include <string>

#include "geograd/models/pointcloud/network.h"
#include "geograd/nn/linear.h"
#include "geograd/nn/norm.h"

namespace geograd::models::dgcnn {

// A convolution without bias and its BatchNorm; LeakyReLU(0.2) follows.
struct ConvBn {
  std::shared_ptr<nn::Linear> conv;  // weight (out, in): torch's (out, in, 1[, 1]) without the 1x1 dims
  std::shared_ptr<nn::BatchNorm> bn;
  Tensor weight() const { return conv->weight; }
  // x (..., in) -> leaky_relu(bn(x W^T)) (..., out); BN over all leading dims.
  Tensor operator()(const Tensor& x) const;
};

// x (..., in) -> leaky_relu(bn(linear(x)), 0.2) (..., out) as one fused op
// (linear_norm_act), with the BatchNorm module's mode, parameters and running
// statistics (counted as BatchNorm::forward counts them).
Tensor linear_bn_lrelu(const Tensor& x, const nn::Linear& linear, nn::BatchNorm& bn);
// The same without the linear map: x (..., bn.num_features) -> leaky_relu(bn(x), 0.2).
Tensor bn_lrelu(const Tensor& x, nn::BatchNorm& bn);

// The base of both networks: registration under the reference's names.
class DgcnnNetwork : public pointcloud::PointNetwork {
 protected:
  // Registers the BatchNorm as `bn_name` and the convolution (in -> out, no bias)
  // as "<conv_name>.0".
  ConvBn conv_bn(const std::string& conv_name, const std::string& bn_name, int64_t in, int64_t out);
  // "conv<index>" and "bn<index>".
  ConvBn conv_bn(int index, int64_t in, int64_t out) {
    return conv_bn("conv" + std::to_string(index), "bn" + std::to_string(index), in, out);
  }
};

// One EdgeConv layer (fused): x (B, N, C), idx (B, N, k) -> (B, N, out).
Tensor edge_conv(const Tensor& x, const Tensor& idx, const ConvBn& layer);

// An EdgeConv block of two convolutions (the segmentation reference's conv1+conv2,
// conv3+conv4): the second acts on every edge before the max over k, so the
// first layer's (B, N, k, C1) activations are formed (from P[idx] + Q, never from
// the 2C-wide edge features); the second's are not (its max over k is inside its
// fused op) -> (B, N, second.out).
Tensor edge_conv2(const Tensor& x, const Tensor& idx, const ConvBn& first, const ConvBn& second);

// A torch state_dict of these networks in the form load_state() takes: drops the
// "convN.1.*" aliases of the top-level "bnN.*" entries (after checking that they
// hold the same values) and squeezes the trailing 1x1 dims of convolution weights
// to the model's shapes. Other names pass through unchanged (strict loading then
// reports them).
std::map<std::string, Tensor> from_torch_state(const std::map<std::string, Tensor>& torch_state,
                                               const nn::Module& model);

}  // namespace geograd::models::dgcnn
