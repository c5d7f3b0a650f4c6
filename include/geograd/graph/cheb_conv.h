#pragma once
// ChebConv (Defferrard et al., NeurIPS 2016) with PyTorch Geometric's layout:
// out = sum_{k < K} T_k W_k^T + b over the Chebyshev terms of the scaled Laplacian
// L~ = scaled_laplacian(graph): T_0 = x, T_1 = L~ x, T_k = 2 L~ T_{k-1} - T_{k-2}.
// Parameters as PyG's state_dict: lins.k.weight (out, in), glorot-initialised, and
// bias (out), zeros.
#include <memory>

#include "geograd/graph/csr.h"
#include "geograd/nn/container.h"

namespace geograd::graph {

class ChebConv : public nn::Module {
 public:
  ChebConv(int64_t in_channels, int64_t out_channels, int K, bool bias = true);
  // x: (N, in), l_scaled: scaled_laplacian(graph) -> (N, out)
  Tensor forward(const Tensor& x, const CsrGraph& l_scaled);

  int64_t in_channels, out_channels;
  int K;
  std::shared_ptr<nn::ModuleList> lins;  // K nn::Linear without bias
  Tensor bias;                            // undefined without one
};

}  // namespace geograd::graph
