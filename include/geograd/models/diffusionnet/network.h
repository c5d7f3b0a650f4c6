#pragma once
// DiffusionNet (Sharp et al., TOG 2022) as nmwsharp/diffusion-net's layers.py
// builds it, on one mesh at a time (the reference trains with batch = None):
//   first_lin (C_in -> W), N blocks, last_lin (W -> C_out), then the read-out.
// A block: x' = learned spectral diffusion of x (spectral/spectral_diffusion.h);
// the per-vertex gradient of x' in the tangent frames, z = (G_x x', G_y x');
// the spatial gradient features tanh(Re(conj(z) . A z)) with A complex-linear
// (A_re + i A_im, no bias; one real A without gradient rotations); then
// x + MLP([x, x', features]) with widths 3W -> W -> W -> W, ReLU between layers
// and, with dropout, Dropout(0.5) before every layer but the first.
// Parameter names follow the reference's state_dict ("block_0.diffusion.diffusion_time",
// "block_0.gradient_features.A_re.weight") except the MLP's, numbered as
// nn::MLP's children ("block_0.mlp.0.weight" for miniMLP_mlp_layer_000).
#include <memory>
#include <string>
#include <vector>

#include "geograd/nn/linear.h"
#include "geograd/nn/mlp.h"
#include "geograd/spectral/operator_tensors.h"

namespace geograd::models::diffusionnet {

// Where the network's outputs live: per vertex, per face (the mean of its three
// vertices) or one row for the mesh (the mass-weighted mean over the vertices,
// which does not depend on how densely a region is sampled).
enum class Readout { Vertices, Faces, GlobalMean };
Readout parse_readout(const std::string& name);  // "vertices", "faces", "global_mean"
const char* readout_name(Readout readout);

struct NetworkConfig {
  int64_t in_channels = 3;
  int64_t out_channels = 1;
  int64_t width = 128;
  int blocks = 4;
  bool dropout = true;
  bool gradient_rotations = true;  // the reference's with_gradient_rotations default
  Readout readout = Readout::Vertices;
};

// Per-channel diffusion times, initialised to 0 and projected to >= 1e-8 before
// every forward pass (in place, outside the graph: projected gradient descent).
class LearnedDiffusion : public nn::Module {
 public:
  explicit LearnedDiffusion(int64_t channels);
  Tensor forward(const Tensor& x, const spectral::SpectralBasis& basis);
  Tensor diffusion_time;
};

// gx, gy: (V, C) gradient components -> (V, C) in (-1, 1).
class SpatialGradientFeatures : public nn::Module {
 public:
  SpatialGradientFeatures(int64_t channels, bool rotations);
  Tensor forward(const Tensor& gx, const Tensor& gy);
  std::shared_ptr<nn::Linear> a_re, a_im;  // a_im null without rotations (a_re is then "A")
};

class DiffusionNetBlock : public nn::Module {
 public:
  DiffusionNetBlock(int64_t width, bool dropout, bool gradient_rotations);
  Tensor forward(const Tensor& x, const spectral::OperatorTensors& ops);
  std::shared_ptr<LearnedDiffusion> diffusion;
  std::shared_ptr<SpatialGradientFeatures> gradient_features;
  std::shared_ptr<nn::MLP> mlp;
};

class DiffusionNet : public nn::Module {
 public:
  explicit DiffusionNet(const NetworkConfig& config);
  // x: (V, in_channels); faces: (3F) int32, needed for the face read-out ->
  // (V | F | 1, out_channels), before any softmax.
  Tensor forward(const Tensor& x, const spectral::OperatorTensors& ops, const Tensor& faces = Tensor());
  NetworkConfig config;
  std::shared_ptr<nn::Linear> first_lin, last_lin;
  std::vector<std::shared_ptr<DiffusionNetBlock>> blocks;
};

}  // namespace geograd::models::diffusionnet
