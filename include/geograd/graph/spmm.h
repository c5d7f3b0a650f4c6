#pragma once
// Sparse x dense products over a CsrGraph: the aggregation step of message passing.
#include <vector>

#include "geograd/graph/csr.h"
#include "geograd/graph/op_registry.h"

namespace geograd {
namespace ops {

// values: (E) or (E, H) edge weights of `a` (H heads), x: (N, F) with F = H * C
//   -> (N, F), out[i, h*C + c] = sum over the entries e of row i of
//   values[e, h] * x[columns[e], h*C + c]. With H = 1 it is A x. Forward and the
// values' gradient run over rows, the input's gradient A^T g over the columns of
// the transpose order, each output row summed in a fixed order by one thread.
struct Spmm {
  static constexpr const char* name = "spmm";
  graph::CsrGraph a;
  Tensor values, x;
  Tensor forward(const Tensor& values, const Tensor& x);
  std::vector<Tensor> backward(const Tensor& g, Needs n);
};

}  // namespace ops

namespace graph {

// A x with the given edge values ((E) or (E, H), see ops::Spmm); differentiable in
// both values and x.
inline Tensor spmm(const CsrGraph& a, const Tensor& values, const Tensor& x) {
  return record(ops::Spmm{a, Tensor(), Tensor()}, values, x);
}
// A x with a's own values (all ones when it has none: the sum over incoming edges).
Tensor spmm(const CsrGraph& a, const Tensor& x);

}  // namespace graph
}  // namespace geograd
