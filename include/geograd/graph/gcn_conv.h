#pragma once
// GCNConv (Kipf and Welling, ICLR 2017) with PyTorch Geometric's layout:
// out = A_hat (x W^T) + b, A_hat = gcn_norm(graph) = D^-1/2 (A + I) D^-1/2.
// Parameters as PyG's state_dict: lin.weight (out, in), glorot-initialised, and
// bias (out), zeros.
#include <memory>

#include "geograd/graph/csr.h"
#include "geograd/nn/linear.h"

namespace geograd::graph {

class GCNConv : public nn::Module {
 public:
  GCNConv(int64_t in_channels, int64_t out_channels, bool bias = true);
  // x: (N, in), a_hat: gcn_norm(graph) with values -> (N, out)
  Tensor forward(const Tensor& x, const CsrGraph& a_hat);

  int64_t in_channels, out_channels;
  std::shared_ptr<nn::Linear> lin;
  Tensor bias;  // undefined without one
};

}  // namespace geograd::graph
