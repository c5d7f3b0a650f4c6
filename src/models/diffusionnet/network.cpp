#include "geograd/models/diffusionnet/network.h"

#include <algorithm>

#include "geograd/core/error.h"
#include "geograd/ops/ops.h"

namespace geograd::models::diffusionnet {

namespace {
constexpr double kMinDiffusionTime = 1e-8;  // the reference's clamp
}  // namespace

Readout parse_readout(const std::string& name) {
  if (name == "vertices") return Readout::Vertices;
  if (name == "faces") return Readout::Faces;
  GEOGRAD_CHECK(name == "global_mean", "unknown DiffusionNet read-out '", name, "' (vertices, faces or global_mean)");
  return Readout::GlobalMean;
}

const char* readout_name(Readout r) {
  switch (r) {
    case Readout::Vertices: return "vertices";
    case Readout::Faces: return "faces";
    case Readout::GlobalMean: return "global_mean";
  }
  return "vertices";
}

LearnedDiffusion::LearnedDiffusion(int64_t channels) {
  diffusion_time = register_parameter("diffusion_time", Tensor::zeros(Shape{channels}));
}

Tensor LearnedDiffusion::forward(const Tensor& x, const spectral::SpectralBasis& basis) {
  dispatch_floating(diffusion_time.dtype(), "diffusion_time", [&](auto zero) {
    using T = decltype(zero);
    T* t = diffusion_time.data<T>();
    for (int64_t c = 0; c < diffusion_time.numel(); ++c) t[c] = std::max(t[c], static_cast<T>(kMinDiffusionTime));
  });
  return spectral::spectral_diffusion(x, diffusion_time, basis);
}

SpatialGradientFeatures::SpatialGradientFeatures(int64_t channels, bool rotations) {
  a_re = register_module(rotations ? "A_re" : "A", std::make_shared<nn::Linear>(channels, channels, false));
  if (rotations) a_im = register_module("A_im", std::make_shared<nn::Linear>(channels, channels, false));
}

Tensor SpatialGradientFeatures::forward(const Tensor& gx, const Tensor& gy) {
  Tensor w_re = a_re->forward(gx), w_im = a_re->forward(gy);
  if (a_im) w_re = w_re - a_im->forward(gy), w_im = w_im + a_im->forward(gx);
  return tanh(gx * w_re + gy * w_im);
}

DiffusionNetBlock::DiffusionNetBlock(int64_t width, bool dropout, bool gradient_rotations) {
  diffusion = register_module("diffusion", std::make_shared<LearnedDiffusion>(width));
  gradient_features =
      register_module("gradient_features", std::make_shared<SpatialGradientFeatures>(width, gradient_rotations));
  nn::MLPOptions mlp_options;
  mlp_options.dropout = dropout ? 0.5 : 0.0;
  mlp = register_module("mlp", std::make_shared<nn::MLP>(std::vector<int64_t>{3 * width, width, width, width},
                                                         mlp_options));
}

Tensor DiffusionNetBlock::forward(const Tensor& x, const spectral::OperatorTensors& ops) {
  const Tensor diffused = diffusion->forward(x, ops.basis);
  const Tensor features = gradient_features->forward(spectral::sparse_product(ops.grad_x, diffused),
                                                     spectral::sparse_product(ops.grad_y, diffused));
  return mlp->forward(concat({x, diffused, features}, 1)) + x;
}

DiffusionNet::DiffusionNet(const NetworkConfig& c) : config(c) {
  GEOGRAD_CHECK(c.in_channels >= 1 && c.out_channels >= 1 && c.width >= 1 && c.blocks >= 1,
                "DiffusionNet: channels, width and blocks must be positive");
  first_lin = register_module("first_lin", std::make_shared<nn::Linear>(c.in_channels, c.width));
  for (int b = 0; b < c.blocks; ++b)
    blocks.push_back(register_module("block_" + std::to_string(b),
                                     std::make_shared<DiffusionNetBlock>(c.width, c.dropout, c.gradient_rotations)));
  last_lin = register_module("last_lin", std::make_shared<nn::Linear>(c.width, c.out_channels));
}

Tensor DiffusionNet::forward(const Tensor& x, const spectral::OperatorTensors& ops, const Tensor& faces) {
  const int64_t V = ops.num_vertices();
  GEOGRAD_CHECK_SHAPE(x.defined() && x.dim() == 2 && x.size(0) == V && x.size(1) == config.in_channels,
                      "DiffusionNet: input must be (", V, ", ", config.in_channels, "), got ",
                      x.defined() ? x.shape().str() : "undefined");
  Tensor h = first_lin->forward(x);
  for (const auto& block : blocks) h = block->forward(h, ops);
  h = last_lin->forward(h);
  switch (config.readout) {
    case Readout::Vertices: return h;
    case Readout::Faces: {
      GEOGRAD_CHECK_SHAPE(faces.defined() && faces.dim() == 1 && faces.numel() % 3 == 0 && faces.dtype() == DType::I32,
                          "DiffusionNet: the face read-out needs faces as (3F) int32");
      const Tensor corners = index_select(h, 0, faces);  // (3F, C)
      return mean(reshape(corners, {faces.numel() / 3, 3, config.out_channels}), {1});
    }
    case Readout::GlobalMean: {
      const Tensor& mass = ops.basis.mass;
      const Tensor weights = (mass / sum(mass).item()).view_as_shape(Shape{1, V});
      return matmul(weights, h);
    }
  }
  return h;
}

}  // namespace geograd::models::diffusionnet
