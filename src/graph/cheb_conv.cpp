#include "geograd/graph/cheb_conv.h"

#include "geograd/graph/spmm.h"
#include "geograd/nn/init.h"
#include "geograd/nn/linear.h"
#include "geograd/ops/elementwise.h"

namespace geograd::graph {

ChebConv::ChebConv(int64_t in, int64_t out, int k, bool with_bias) : in_channels(in), out_channels(out), K(k) {
  GEOGRAD_CHECK(K >= 1, "ChebConv: K must be at least 1, got ", K);
  lins = register_module("lins", std::make_shared<nn::ModuleList>());
  for (int i = 0; i < K; ++i) nn::init::xavier_uniform(lins->emplace_back<nn::Linear>(in, out, false)->weight);
  if (with_bias) bias = register_parameter("bias", Tensor::zeros(Shape{out}));
}

Tensor ChebConv::forward(const Tensor& x, const CsrGraph& l_scaled) {
  GEOGRAD_CHECK_SHAPE(x.defined() && x.dim() == 2 && x.size(1) == in_channels, "ChebConv(", in_channels, ", ",
                      out_channels, "): x must be (N, ", in_channels, "), got ",
                      x.defined() ? x.shape().str() : "undefined");
  GEOGRAD_CHECK(l_scaled.values().defined(), "ChebConv: the graph has no values; pass scaled_laplacian(graph)");
  auto term = [&](int k, const Tensor& t) { return lins->at<nn::Linear>(k)->forward(t); };
  Tensor out = term(0, x), previous = x, current;
  if (K > 1) {
    current = spmm(l_scaled, x);
    out = out + term(1, current);
  }
  for (int k = 2; k < K; ++k) {
    Tensor next = 2.0 * spmm(l_scaled, current) - previous;
    out = out + term(k, next);
    previous = current, current = next;
  }
  return bias.defined() ? out + bias : out;
}

}  // namespace geograd::graph
