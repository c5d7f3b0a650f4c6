#pragma once
// gather_linear: gather K neighbours of every row from an index table, then one
// linear map over the concatenated neighbour features: the shape of spiral
// convolution (MeshConv and EdgeConv have fused ops of their own).
//
// No gathered (M, K*C) matrix is ever built: the kernels of tensor/gemm_rows.h
// read each neighbour row where it lies. Forward: out[m] = sum_k x[nbr[m, k]] W_k^T
// with W_k = weight[:, k*C : (k+1)*C]. Backward, with G[n, k, :] the sum of g[m]
// over the (m, k) with nbr[m, k] == n (ascending m, through a CSR reverse index):
//   dX[n] = sum_k G[n, k, :] W_k           rows pointing into g, no scatter
//   dW_k  = sum_m g[m]^T x[nbr[m, k]]      fixed chunks of m, partials summed in order
// Bits do not depend on the thread count. Runs in the element type: the bfloat16
// matmul precision does not apply to this op.
#include <vector>

#include "geograd/ops/record.h"

namespace geograd {
namespace ops {

// x: (N, C), nbr: (M, K) int32 row ids in [0, N) or -1 (reads zeros),
// weight: (Cout, K*C), neighbour-major (columns k*C .. k*C+C-1 act on neighbour k),
// bias: (Cout) or undefined -> (M, Cout).
struct GatherLinear {
  static constexpr const char* name = "gather_linear";
  Tensor x, nbr, w;
  bool has_bias = false;
  Tensor forward(const Tensor& input, const Tensor& neighbours, const Tensor& weight, const Tensor& bias);
  std::vector<Tensor> backward(const Tensor& g, Needs n);
};

}  // namespace ops

inline Tensor gather_linear(const Tensor& x, const Tensor& nbr, const Tensor& weight, const Tensor& bias = Tensor()) {
  return record(ops::GatherLinear{}, x, nbr, weight, bias);
}

}  // namespace geograd
