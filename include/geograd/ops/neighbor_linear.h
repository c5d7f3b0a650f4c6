#pragma once
// gather_linear: gather K neighbours of every row from an index table, then one
// linear map over the concatenated neighbour features. MeshConv, spiral
// convolution and EdgeConv are built on it.
//
// Forward gathers blocks of rows into a thread-local buffer and runs one GEMM per
// block, so the (M, K*C) gathered matrix never exists. Backward never gathers:
// with G[n, k, :] = sum of g[m, :] over the (m, k) with nbr[m, k] == n (built per
// block of source rows through a CSR reverse index, summed in ascending m),
//   dX[n]  = sum_k G[n, k, :] W_k          one GEMM per block of n
//   dW_k^T = sum_n X[n]^T G[n, k, :]       one GEMM per block, per-thread partials
// where W_k = weight[:, k*C : (k+1)*C]. Deterministic for a given thread count.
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
