#include "geograd/models/dgcnn/blocks.h"

#include <cstring>

#include "geograd/nn/container.h"
#include "geograd/ops/fused_linear_norm.h"
#include "geograd/ops/elementwise.h"
#include "geograd/ops/linalg.h"
#include "geograd/ops/shape.h"
#include "geograd/points/edge_conv.h"

namespace geograd::models::dgcnn {

namespace {
constexpr double kSlope = 0.2;  // LeakyReLU of every DGCNN layer
}  // namespace

namespace {
// act(bn(x W^T + b)); W undefined: act(bn(x)); max_over_points: its max over dim -2.
Tensor norm_lrelu(const Tensor& x, const Tensor& weight, const Tensor& bias, nn::BatchNorm& bn, const char* who,
                  bool max_over_points = false) {
  GEOGRAD_CHECK(bn.options.affine, "dgcnn ", who, ": the BatchNorm must be affine (DGCNN's are)");
  const int64_t in = weight.defined() ? weight.size(1) : bn.num_features;
  GEOGRAD_CHECK_SHAPE(x.defined() && x.dim() >= 1 && x.size(-1) == in, "dgcnn ", who, ": x ",
                      x.defined() ? x.shape().str() : "undefined", " must end in ", in, " channels");
  const bool track = bn.options.track_running_stats;
  LinearNormOptions o;
  o.training = bn.is_training() || !track;  // as BatchNorm: batch statistics without running ones
  o.momentum = points::count_batch(bn);
  o.eps = bn.options.eps;
  o.activation = FusedActivation::LeakyRelu;
  o.negative_slope = kSlope;
  o.max_over_points = max_over_points;
  return linear_norm_act(x, weight, bias, bn.weight, bn.bias, track ? bn.running_mean : Tensor(),
                         track ? bn.running_var : Tensor(), o);
}
}  // namespace

Tensor linear_bn_lrelu(const Tensor& x, const nn::Linear& linear, nn::BatchNorm& bn) {
  return norm_lrelu(x, linear.weight, linear.bias, bn, "linear_bn_lrelu");
}

Tensor bn_lrelu(const Tensor& x, nn::BatchNorm& bn) { return norm_lrelu(x, Tensor(), Tensor(), bn, "bn_lrelu"); }

Tensor ConvBn::operator()(const Tensor& x) const { return linear_bn_lrelu(x, *conv, *bn); }

ConvBn DgcnnNetwork::conv_bn(const std::string& conv_name, const std::string& bn_name, int64_t in, int64_t out) {
  ConvBn l;
  l.bn = register_module(bn_name, std::make_shared<nn::BatchNorm>(out));
  auto seq = register_module(conv_name, std::make_shared<nn::Sequential>());
  l.conv = seq->push_back(std::make_shared<nn::Linear>(in, out, /*bias=*/false));
  return l;
}

Tensor edge_conv(const Tensor& x, const Tensor& idx, const ConvBn& layer) {
  return points::edge_conv(x, idx, layer.weight(), *layer.bn, kSlope);
}

Tensor edge_conv2(const Tensor& x, const Tensor& idx, const ConvBn& first, const ConvBn& second) {
  GEOGRAD_CHECK_SHAPE(x.defined() && x.dim() == 3, "dgcnn edge_conv2: x must be (B, N, C), got ",
                      x.defined() ? x.shape().str() : "undefined");
  const int64_t C = x.size(2);
  const Tensor& w = first.weight();
  GEOGRAD_CHECK_SHAPE(w.dim() == 2 && w.size(1) == 2 * C, "dgcnn edge_conv2: weight ", w.shape().str(),
                      " must be (C', 2C = ", 2 * C, ") for x ", x.shape().str());
  const Tensor w1 = slice(w, 1, 0, C), w2 = slice(w, 1, C, 2 * C);
  // W [x_j - x_i; x_i] = W1 x_j + (W2 - W1) x_i = P[j] + Q[i]
  const Tensor y = points::gather_neighbours(linear(x, w1), idx) + unsqueeze(linear(x, w2 - w1), 2);
  // The second layer's max over the k neighbours inside its fused op: its
  // activated (B, N, k, C2) output and that output's gradient are never formed.
  return norm_lrelu(bn_lrelu(y, *first.bn), second.weight(), Tensor(), *second.bn, "edge_conv2",
                    /*max_over_points=*/true);
}

std::map<std::string, Tensor> from_torch_state(const std::map<std::string, Tensor>& torch_state,
                                               const nn::Module& model) {
  const std::map<std::string, Tensor> mine = model.state();
  std::map<std::string, Tensor> out;
  for (const auto& [name, t] : torch_state) {
    // "convN.1.<x>" is the BatchNorm inside convN's Sequential, an alias of "bnN.<x>".
    const size_t dot = name.find('.');
    if (name.rfind("conv", 0) == 0 && dot != std::string::npos && name.compare(dot, 3, ".1.") == 0 && !mine.count(name)) {
      const std::string alias = "bn" + name.substr(4, dot - 4) + name.substr(dot + 2);
      const auto it = torch_state.find(alias);
      GEOGRAD_CHECK(it != torch_state.end(), "dgcnn from_torch_state: ", name, " has no top-level twin ", alias);
      GEOGRAD_CHECK(it->second.shape() == t.shape() && it->second.dtype() == t.dtype() &&
                        std::memcmp(it->second.raw_data(), t.raw_data(), t.nbytes()) == 0,
                    "dgcnn from_torch_state: ", name, " differs from ", alias, " (not a torch DGCNN state_dict?)");
      continue;
    }
    Tensor v = t;
    const auto m = mine.find(name);
    if (m != mine.end() && t.dim() > m->second.dim() && t.numel() == m->second.numel()) {
      bool trailing_ones = true;
      for (int d = m->second.dim(); d < t.dim(); ++d) trailing_ones = trailing_ones && t.size(d) == 1;
      if (trailing_ones) v = t.view_as_shape(m->second.shape());
    }
    out.emplace(name, v);
  }
  return out;
}

}  // namespace geograd::models::dgcnn
