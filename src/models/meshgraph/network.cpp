#include "geograd/models/meshgraph/network.h"

#include <string>

#include "geograd/graph/operators.h"
#include "geograd/ops/dropout.h"
#include "geograd/ops/index.h"
#include "geograd/ops/shape.h"

namespace geograd::models::meshgraph {

graph::CsrGraph block_operator(const MeshGraphConfig& config, const graph::CsrGraph& vertex_graph) {
  return uses_attention(config) ? graph::with_self_loops(vertex_graph) : graph::gcn_norm(vertex_graph);
}

VertexSegmenter::VertexSegmenter(const MeshGraphConfig& c) : config(c) {
  const int64_t W = c.width;
  stem_ = register_module("stem", std::make_shared<nn::Linear>(c.input_features, W, false));
  stem_norm_ = register_module("stem_norm", std::make_shared<nn::BatchNorm>(W));
  for (int b = 0; b < c.blocks; ++b) {
    const std::string name = "block" + std::to_string(b);
    if (uses_attention(c)) {
      graph::GATOptions o;
      o.heads = c.heads;
      o.bias = false;  // BatchNorm follows
      gat_.push_back(register_module(name, std::make_shared<graph::GATConv>(W, W / c.heads, o)));
    } else {
      gcn_.push_back(register_module(name, std::make_shared<graph::GCNConv>(W, W, false)));
    }
    norms_.push_back(register_module(name + "_norm", std::make_shared<nn::BatchNorm>(W)));
  }
  head_ = register_module("head", std::make_shared<nn::Linear>(2 * W, W, false));
  head_norm_ = register_module("head_norm", std::make_shared<nn::BatchNorm>(W));
  classifier_ = register_module("classifier", std::make_shared<nn::Linear>(W, c.num_classes));
}

Tensor VertexSegmenter::forward(const GraphInput& in) {
  GEOGRAD_CHECK_SHAPE(in.features.defined() && in.features.dim() == 2 && in.features.size(1) == config.input_features &&
                          in.features.size(0) == in.op.num_nodes(),
                      "VertexSegmenter: features must be (N, ", config.input_features, ") with N = ", in.op.num_nodes(),
                      " vertices");
  const double p = config.dropout;
  Tensor x = stem_norm_->forward(stem_->forward(in.features), {Tensor(), true});
  for (int b = 0; b < config.blocks; ++b) {
    const Tensor y = uses_attention(config) ? gat_[b]->forward(x, in.op) : gcn_[b]->forward(x, in.op);
    x = dropout(norms_[b]->forward(y, {x, true}), p, is_training());
  }
  const Tensor global = index_select(scatter_max(x, in.graph_id, in.num_graphs), 0, in.graph_id);
  x = head_norm_->forward(head_->forward(concat({x, global}, 1)), {Tensor(), true});
  return classifier_->forward(dropout(x, p, is_training()));
}

}  // namespace geograd::models::meshgraph
