#pragma once
// GATConv (Velickovic et al., ICLR 2018) with PyTorch Geometric's layout: per head
// h, z = x W^T split into heads, e_ij = LeakyReLU(<att_src_h, z_j> + <att_dst_h, z_i>)
// over the edges j -> i (self loops included), alpha = softmax of e over each node's
// incoming edges, dropout on alpha in training, out_i = sum_j alpha_ij z_j; heads
// concatenated (H * out) or averaged (out), then the bias.
// Parameters as PyG's state_dict: lin.weight (H * out, in), att_src and att_dst
// (1, H, out), glorot-initialised, and bias (H * out or out), zeros.
#include <memory>

#include "geograd/graph/csr.h"
#include "geograd/nn/linear.h"

namespace geograd::graph {

struct GATOptions {
  int64_t heads = 1;
  bool concat = true;           // concatenate heads (else average them)
  double negative_slope = 0.2;  // LeakyReLU's on the scores
  double dropout = 0.0;         // on the attention coefficients, in training
  bool bias = true;
};

class GATConv : public nn::Module {
 public:
  GATConv(int64_t in_channels, int64_t out_channels, GATOptions options = {});
  // x: (N, in), graph: with_self_loops(graph) -> (N, H * out) or (N, out)
  Tensor forward(const Tensor& x, const CsrGraph& graph);

  int64_t in_channels, out_channels;
  GATOptions options;
  std::shared_ptr<nn::Linear> lin;
  Tensor att_src, att_dst, bias;  // bias undefined without one
};

}  // namespace geograd::graph
