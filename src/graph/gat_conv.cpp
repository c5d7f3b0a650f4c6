#include "geograd/graph/gat_conv.h"

#include <cmath>

#include "geograd/graph/segment_softmax.h"
#include "geograd/graph/spmm.h"
#include "geograd/nn/init.h"
#include "geograd/ops/dropout.h"
#include "geograd/ops/elementwise.h"
#include "geograd/ops/index.h"
#include "geograd/ops/linalg.h"
#include "geograd/ops/reduce.h"
#include "geograd/ops/shape.h"

namespace geograd::graph {

namespace {
// PyG's glorot on the last two dims: U(+-sqrt(6 / (size(-2) + size(-1)))), which
// for (1, H, C) is not torch's xavier_uniform (whose fans would be H * C and C).
void glorot(Tensor& t) {
  const double bound = std::sqrt(6.0 / static_cast<double>(t.size(-2) + t.size(-1)));
  nn::init::uniform(t, -bound, bound);
}
}  // namespace

GATConv::GATConv(int64_t in, int64_t out, GATOptions opt) : in_channels(in), out_channels(out), options(opt) {
  GEOGRAD_CHECK(opt.heads >= 1, "GATConv: heads must be at least 1, got ", opt.heads);
  GEOGRAD_CHECK(opt.dropout >= 0 && opt.dropout < 1, "GATConv: dropout must be in [0, 1), got ", opt.dropout);
  const int64_t H = opt.heads;
  lin = register_module("lin", std::make_shared<nn::Linear>(in, H * out, false));
  glorot(lin->weight);
  att_src = register_parameter("att_src", Tensor::empty(Shape{1, H, out}));
  att_dst = register_parameter("att_dst", Tensor::empty(Shape{1, H, out}));
  glorot(att_src);
  glorot(att_dst);
  if (opt.bias) bias = register_parameter("bias", Tensor::zeros(Shape{opt.concat ? H * out : out}));
}

Tensor GATConv::forward(const Tensor& x, const CsrGraph& graph) {
  GEOGRAD_CHECK_SHAPE(x.defined() && x.dim() == 2 && x.size(1) == in_channels && x.size(0) == graph.num_nodes(),
                      "GATConv(", in_channels, ", ", out_channels, "): x must be (N, ", in_channels, ") with N = ",
                      graph.num_nodes(), " nodes, got ", x.defined() ? x.shape().str() : "undefined");
  const int64_t N = x.size(0), H = options.heads, C = out_channels;
  const Tensor z = linear(x, lin->weight);  // (N, H * C)
  const Tensor heads = reshape(z, {N, H, C});
  const Tensor score_src = sum(heads * att_src, {2}), score_dst = sum(heads * att_dst, {2});  // (N, H)
  const Tensor scores = leaky_relu(index_select(score_src, 0, graph.columns()) +
                                       index_select(score_dst, 0, graph.rows()),
                                   options.negative_slope);  // (E, H)
  const Tensor alpha = dropout(segment_softmax(graph, scores), options.dropout, is_training());
  Tensor out = spmm(graph, alpha, z);  // (N, H * C)
  if (!options.concat) out = mean(reshape(out, {N, H, C}), {1});
  return bias.defined() ? out + bias : out;
}

}  // namespace geograd::graph
