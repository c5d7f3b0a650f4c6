// Gradcheck cases of graph/'s ops on a small directed graph that is not symmetric
// (so A^T differs from A), with a self loop, a node without incoming edges and
// rows of 1 to 3 entries: spmm in its values and its input, with one and with two
// heads, segment_softmax, and the three convolutions as composites.
#include <memory>

#include "geograd/core/random.h"
#include "geograd/graph/cheb_conv.h"
#include "geograd/graph/gat_conv.h"
#include "geograd/graph/gcn_conv.h"
#include "geograd/graph/operators.h"
#include "geograd/graph/segment_softmax.h"
#include "geograd/graph/spmm.h"
#include "ops/op_case.h"

namespace geograd::testing {

namespace {
// Edges source -> target: 1->0, 2->0, 0->1, 3->1, 2->2, 0->3, 1->3, 4->3; node 4 has none in.
graph::CsrGraph small_graph() { return graph::from_edges(5, {0, 0, 1, 1, 2, 3, 3, 3}, {1, 2, 0, 3, 2, 0, 1, 4}); }

template <class M>
std::shared_ptr<M> in_float64(std::shared_ptr<M> m) {
  m->to(DType::F64);
  return m;
}
}  // namespace

void add_graph_cases(std::vector<GradCase>& v) {
  const graph::CsrGraph g = small_graph();
  v.push_back(op_case(
      "spmm", "spmm_values_and_x", [] { return Inputs{rand_input({8}), rand_input({5, 3})}; },
      [g](const Inputs& in) { return graph::spmm(g, in[0], in[1]); }));
  v.push_back(op_case(
      "spmm", "spmm_two_heads", [] { return Inputs{rand_input({8, 2}), rand_input({5, 6})}; },
      [g](const Inputs& in) { return graph::spmm(g, in[0], in[1]); }));
  v.push_back(op_case(
      "segment_softmax", "segment_softmax_two_heads", [] { return Inputs{rand_input({8, 2}, -3, 3)}; },
      [g](const Inputs& in) { return graph::segment_softmax(g, in[0]); }));
  v.push_back(op_case(
      "segment_softmax", "segment_softmax_one_score", [] { return Inputs{rand_input({8})}; },
      [g](const Inputs& in) { return graph::segment_softmax(g, in[0]); }));

  manual_seed(7);
  const auto gcn = in_float64(std::make_shared<graph::GCNConv>(3, 4));
  const graph::CsrGraph a_hat = graph::gcn_norm(g, DType::F64);
  v.push_back(op_case(
      "gcn_conv", "gcn_conv", [] { return Inputs{rand_input({5, 3})}; },
      [gcn, a_hat](const Inputs& in) { return gcn->forward(in[0], a_hat); }, true));
  const auto cheb = in_float64(std::make_shared<graph::ChebConv>(3, 2, 4));
  const graph::CsrGraph l_scaled = graph::scaled_laplacian(g, 2.0, DType::F64);
  v.push_back(op_case(
      "cheb_conv", "cheb_conv_k4", [] { return Inputs{rand_input({5, 3})}; },
      [cheb, l_scaled](const Inputs& in) { return cheb->forward(in[0], l_scaled); }, true));
  graph::GATOptions o;
  o.heads = 2;
  const auto gat = in_float64(std::make_shared<graph::GATConv>(3, 2, o));
  const graph::CsrGraph looped = graph::with_self_loops(g);
  v.push_back(op_case(
      "gat_conv", "gat_conv_two_heads", [] { return Inputs{rand_input({5, 3})}; },
      [gat, looped](const Inputs& in) { return gat->forward(in[0], looped); }, true));
}

}  // namespace geograd::testing
