#include "geograd/autograd/grad_mode.h"
#include "geograd/models/dgcnn/networks.h"
#include "geograd/ops/elementwise.h"
#include "geograd/ops/linalg.h"
#include "geograd/ops/reduce.h"
#include "geograd/ops/shape.h"
#include "geograd/points/knn.h"

namespace geograd::models::dgcnn {

Tensor point_input(const PointBatch& batch, const PointModelConfig& c, const char* network) {
  const Tensor& xyz = batch.xyz;
  GEOGRAD_CHECK_SHAPE(xyz.defined() && xyz.dim() == 3 && xyz.size(2) == 3, network, ": xyz must be (B, N, 3), got ",
                      xyz.defined() ? xyz.shape().str() : "undefined");
  GEOGRAD_CHECK_SHAPE(xyz.size(1) >= c.k, network, ": ", xyz.size(1), " points per cloud, fewer than k = ", c.k);
  if (c.input_features == 0) return xyz;
  const Tensor& f = batch.features;
  GEOGRAD_CHECK_SHAPE(f.defined() && f.dim() == 3 && f.size(0) == xyz.size(0) && f.size(1) == xyz.size(1) &&
                          f.size(2) == c.input_features,
                      network, ": the config takes ", c.input_features, " features per point, (B, N, ",
                      c.input_features, ") for xyz ", xyz.shape().str(), ", got ",
                      f.defined() ? f.shape().str() : "undefined");
  return concat({xyz, f}, 2);
}

DgcnnClassifier::DgcnnClassifier(const PointModelConfig& c, const DgcnnClassifierWidths& w) : config_(c) {
  GEOGRAD_CHECK(c.num_classes > 0 && c.k > 0 && c.emb_dims > 0, "DgcnnClassifier: num_classes (", c.num_classes,
                "), k (", c.k, ") and emb_dims (", c.emb_dims, ") must be positive");
  GEOGRAD_CHECK(!w.edge.empty() && w.head1 > 0 && w.head2 > 0, "DgcnnClassifier: needs at least one EdgeConv layer");
  int64_t in = 3 + c.input_features, concat_width = 0;
  const int L = static_cast<int>(w.edge.size());
  for (int l = 0; l < L; ++l) {
    edge_.push_back(conv_bn(l + 1, 2 * in, w.edge[l]));
    in = w.edge[l];
    concat_width += in;
  }
  embed_ = conv_bn(L + 1, concat_width, c.emb_dims);
  linear1_ = register_module("linear1", std::make_shared<nn::Linear>(2 * c.emb_dims, w.head1, false));
  bn6_ = register_module("bn" + std::to_string(L + 2), std::make_shared<nn::BatchNorm>(w.head1));
  dp1_ = register_module("dp1", std::make_shared<nn::Dropout>(c.dropout));
  linear2_ = register_module("linear2", std::make_shared<nn::Linear>(w.head1, w.head2));
  bn7_ = register_module("bn" + std::to_string(L + 3), std::make_shared<nn::BatchNorm>(w.head2));
  dp2_ = register_module("dp2", std::make_shared<nn::Dropout>(c.dropout));
  linear3_ = register_module("linear3", std::make_shared<nn::Linear>(w.head2, c.num_classes));
}

Tensor DgcnnClassifier::forward(const PointBatch& batch) {
  Tensor x = point_input(batch, config_, "DgcnnClassifier");
  std::vector<Tensor> per_layer;
  for (size_t l = 0; l < edge_.size(); ++l) {
    // The graph of the current features; the first from xyz alone (= the input
    // without extra features, as the reference).
    const Tensor idx = points::knn(l == 0 ? batch.xyz : x, config_.k);
    x = edge_conv(x, idx, edge_[l]);
    per_layer.push_back(x);
  }
  const Tensor h = embed_(concat(per_layer, 2));  // (B, N, emb_dims)
  Tensor g = concat({max(h, {1}), mean(h, {1})}, 1);
  g = (*dp1_)(linear_bn_lrelu(g, *linear1_, *bn6_));
  g = (*dp2_)(linear_bn_lrelu(g, *linear2_, *bn7_));
  return (*linear3_)(g);
}

}  // namespace geograd::models::dgcnn
