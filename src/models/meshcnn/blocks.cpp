#include "geograd/models/meshcnn/blocks.h"

#include "geograd/mesh/mesh_conv.h"
#include "geograd/nn/init.h"
#include "geograd/ops/ops.h"

namespace geograd::models::meshcnn {

namespace {
constexpr double kInitGain = 0.02;

// x1 -> blocks x [conv -> IN -> + x1 -> ReLU], the tail DownConv and UpConv share.
Tensor residual_blocks(Tensor x1, const Tensor& gemm, const nn::ModuleList& convs) {
  for (size_t j = 0; j < convs.size(); ++j) {
    const Tensor x2 = convs.at<MeshConvLayer>(j)->forward(x1, gemm);
    x1 = instance_norm(x2, Tensor(), Tensor(), 1e-5, NormFusion{x1, true});
  }
  return x1;
}

std::shared_ptr<nn::ModuleList> conv_list(int64_t channels, int blocks) {
  auto list = std::make_shared<nn::ModuleList>();
  for (int j = 0; j < blocks; ++j) list->emplace_back<MeshConvLayer>(channels, channels, true);
  return list;
}
}  // namespace

MeshConvLayer::MeshConvLayer(int64_t in_channels, int64_t out_channels, bool with_bias) {
  weight = register_parameter("weight", Tensor::empty({out_channels, 5 * in_channels}));
  nn::init::normal(weight, 0.0, kInitGain);
  if (with_bias) bias = register_parameter("bias", Tensor::zeros({out_channels}));
}

Tensor MeshConvLayer::forward(const Tensor& x, const Tensor& gemm) const {
  return mesh::mesh_conv(x, gemm, weight, bias);
}

MResConv::MResConv(int64_t in_channels, int64_t out_channels, int skips) {
  conv0_ = register_module("conv0", std::make_shared<MeshConvLayer>(in_channels, out_channels, false));
  for (int i = 1; i <= skips; ++i) {
    auto bn = register_module("bn" + std::to_string(i), std::make_shared<nn::BatchNorm>(out_channels));
    nn::init::normal(bn->weight, 1.0, kInitGain);
    bn_.push_back(bn);
    conv_.push_back(
        register_module("conv" + std::to_string(i), std::make_shared<MeshConvLayer>(out_channels, out_channels, false)));
  }
}

Tensor MResConv::forward(const Tensor& input, const Tensor& gemm) const {
  Tensor x = conv0_->forward(input, gemm);
  const Tensor x1 = x;
  const NormFusion relu_first{Tensor(), false, true};  // bn_i(relu(x)) in one op
  for (size_t i = 0; i < conv_.size(); ++i) x = conv_[i]->forward(bn_[i]->forward(x, relu_first), gemm);
  return relu(x + x1);
}

DownConv::DownConv(int64_t in_channels, int64_t out_channels, int blocks) {
  conv1_ = register_module("conv1", std::make_shared<MeshConvLayer>(in_channels, out_channels, true));
  conv2_ = register_module("conv2", conv_list(out_channels, blocks));
}

Tensor DownConv::forward(const Tensor& x, const Tensor& gemm) const {
  const Tensor x1 = instance_norm(conv1_->forward(x, gemm), Tensor(), Tensor(), 1e-5, NormFusion{Tensor(), true});
  return residual_blocks(x1, gemm, *conv2_);
}

UpConv::UpConv(int64_t in_channels, int64_t out_channels, int blocks, bool transfer_data)
    : DownConv(transfer_data ? 2 * out_channels : out_channels, out_channels, blocks) {
  up_conv_ = register_module("up_conv", std::make_shared<MeshConvLayer>(in_channels, out_channels, true));
}

}  // namespace geograd::models::meshcnn
