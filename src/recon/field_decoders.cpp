// DeepSDF's and Occupancy Networks' decoders (see recon/field_decoders.h).
#include "geograd/recon/field_decoders.h"

#include <string>

#include "geograd/core/error.h"
#include "geograd/nn/init.h"
#include "geograd/nn/linear.h"
#include "geograd/ops/dropout.h"
#include "geograd/ops/elementwise.h"
#include "geograd/ops/shape.h"

namespace geograd::recon {

SdfDecoder::SdfDecoder(const SdfDecoderConfig& c) : config_(c) {
  const int64_t in = c.latent + 3;
  GEOGRAD_CHECK(c.latent >= 0 && c.layers >= 2 && c.skip >= 1 && c.skip < c.layers && c.width > in &&
                    c.dropout >= 0 && c.dropout < 1,
                "SdfDecoder: latent ", c.latent, ", ", c.layers, " layers of ", c.width, ", skip at ", c.skip,
                ", dropout ", c.dropout, " (need 2+ layers, the skip inside them, width above latent + 3)");
  for (int l = 0; l < c.layers; ++l) {
    const int64_t from = l == 0 ? in : c.width, to = l + 1 == c.skip ? c.width - in : c.width;
    hidden_.push_back(register_module("lin" + std::to_string(l), std::make_shared<nn::WeightNormLinear>(from, to)));
  }
  out_ = register_module("lin" + std::to_string(c.layers), std::make_shared<nn::Linear>(c.width, 1));
}

Tensor SdfDecoder::forward(const Tensor& input) {
  GEOGRAD_CHECK_SHAPE(input.dim() == 2 && input.size(1) == config_.latent + 3, "SdfDecoder: input of shape ",
                      input.shape().str(), ", expected (N, ", config_.latent + 3, ")");
  Tensor x = input;
  for (int l = 0; l < config_.layers; ++l) {
    if (l == config_.skip) x = concat({x, input}, 1);
    x = relu(hidden_[l]->forward(x));
    if (config_.dropout > 0) x = dropout(x, config_.dropout, is_training());
  }
  return tanh(out_->forward(x));
}

struct OccupancyDecoder::Block : nn::Module {
  explicit Block(int64_t width) {
    fc_0 = register_module("fc_0", std::make_shared<nn::Linear>(width, width));
    fc_1 = register_module("fc_1", std::make_shared<nn::Linear>(width, width));
    nn::init::zeros(fc_1->weight);
  }
  Tensor forward(const Tensor& x) { return x + fc_1->forward(relu(fc_0->forward(relu(x)))); }
  std::shared_ptr<nn::Linear> fc_0, fc_1;
};

OccupancyDecoder::OccupancyDecoder(const OccupancyDecoderConfig& c) {
  GEOGRAD_CHECK(c.width >= 1 && c.blocks >= 0, "OccupancyDecoder: width ", c.width, ", ", c.blocks, " blocks");
  fc_p_ = register_module("fc_p", std::make_shared<nn::Linear>(3, c.width));
  for (int b = 0; b < c.blocks; ++b)
    blocks_.push_back(register_module("block" + std::to_string(b), std::make_shared<Block>(c.width)));
  fc_out_ = register_module("fc_out", std::make_shared<nn::Linear>(c.width, 1));
}

Tensor OccupancyDecoder::forward(const Tensor& points) {
  GEOGRAD_CHECK_SHAPE(points.dim() == 2 && points.size(1) == 3, "OccupancyDecoder: input of shape ",
                      points.shape().str(), ", expected (N, 3)");
  Tensor x = fc_p_->forward(points);
  for (const auto& b : blocks_) x = b->forward(x);
  return fc_out_->forward(relu(x));
}

}  // namespace geograd::recon
