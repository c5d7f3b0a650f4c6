#pragma once
// The networks of the learned implicit surfaces: a point (with an optional latent
// code before it) in, one value per point out. Both are nn::Layers mapping
// (N, latent + 3) -> (N, 1) and keep the references' parameter names.
//
// SdfDecoder: DeepSDF's decoder (Park et al. 2019; facebookresearch/DeepSDF,
// networks/deep_sdf_decoder.py with examples/*/specs.json): `layers` fully connected
// layers lin0 .. lin{layers-1} of `width` units, each weight-normalised
// (nn::WeightNormLinear) and followed by ReLU and dropout; at layer `skip` the
// input is concatenated again ([x, input]), so the layer before it is
// width - (latent + 3) wide; then lin{layers} to one value and tanh (always: the
// reference's `th`). The paper's configuration: latent 256, 8 x 512, skip 4,
// dropout 0.2: 1,843,195 parameters.
//
// OccupancyDecoder: the unconditioned decoder of Occupancy Networks (Mescheder et
// al. 2019; autonomousvision/occupancy_networks, im2mesh/onet/models/decoder.py
// `Decoder` with z_dim = c_dim = 0): fc_p (3 -> width), `blocks` ResNet blocks
// block0 .. (x + fc_1(relu(fc_0(relu(x)))), fc_1's weight initialised to zero),
// then relu and fc_out (width -> 1): the occupancy logit. The paper's width: 256.
#include <memory>
#include <vector>

#include "geograd/nn/module.h"

namespace geograd::nn {
class WeightNormLinear;
class Linear;
}  // namespace geograd::nn

namespace geograd::recon {

struct SdfDecoderConfig {
  int64_t latent = 0;  // DeepSDF's code length (0 when one shape is fitted)
  int64_t width = 512;
  int layers = 8;      // weight-normalised hidden layers
  int skip = 4;        // the layer whose input is [x, input]; in [1, layers)
  double dropout = 0;  // after every hidden layer (DeepSDF trains its shape space with 0.2)
};

class SdfDecoder : public nn::Layer {
 public:
  explicit SdfDecoder(const SdfDecoderConfig& config);
  Tensor forward(const Tensor& input) override;  // (N, latent + 3) -> (N, 1) in (-1, 1)
  const SdfDecoderConfig& config() const { return config_; }

 private:
  SdfDecoderConfig config_;
  std::vector<std::shared_ptr<nn::WeightNormLinear>> hidden_;
  std::shared_ptr<nn::Linear> out_;
};

struct OccupancyDecoderConfig {
  int64_t width = 256;
  int blocks = 5;
};

class OccupancyDecoder : public nn::Layer {
 public:
  explicit OccupancyDecoder(const OccupancyDecoderConfig& config);
  Tensor forward(const Tensor& points) override;  // (N, 3) -> (N, 1) logits

 private:
  struct Block;
  std::shared_ptr<nn::Linear> fc_p_, fc_out_;
  std::vector<std::shared_ptr<Block>> blocks_;
};

}  // namespace geograd::recon
