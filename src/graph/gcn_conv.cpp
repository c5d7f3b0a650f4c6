#include "geograd/graph/gcn_conv.h"

#include "geograd/graph/spmm.h"
#include "geograd/nn/init.h"
#include "geograd/ops/elementwise.h"
#include "geograd/ops/linalg.h"

namespace geograd::graph {

GCNConv::GCNConv(int64_t in, int64_t out, bool with_bias) : in_channels(in), out_channels(out) {
  lin = register_module("lin", std::make_shared<nn::Linear>(in, out, false));
  nn::init::xavier_uniform(lin->weight);  // PyG's glorot: U(+-sqrt(6 / (in + out)))
  if (with_bias) bias = register_parameter("bias", Tensor::zeros(Shape{out}));
}

Tensor GCNConv::forward(const Tensor& x, const CsrGraph& a_hat) {
  GEOGRAD_CHECK_SHAPE(x.defined() && x.dim() == 2 && x.size(1) == in_channels, "GCNConv(", in_channels, ", ",
                      out_channels, "): x must be (N, ", in_channels, "), got ",
                      x.defined() ? x.shape().str() : "undefined");
  GEOGRAD_CHECK(a_hat.values().defined(), "GCNConv: the graph has no values; pass gcn_norm(graph)");
  // A (x W^T) = (A x) W^T: the sparse product runs on the narrower side.
  const Tensor y = in_channels < out_channels ? linear(spmm(a_hat, x), lin->weight)
                                              : spmm(a_hat, linear(x, lin->weight));
  return bias.defined() ? y + bias : y;
}

}  // namespace geograd::graph
