#include "geograd/models/dgcnn/networks.h"
#include "geograd/ops/linalg.h"
#include "geograd/ops/reduce.h"
#include "geograd/ops/shape.h"
#include "geograd/points/knn.h"

namespace geograd::models::dgcnn {

DgcnnSegmenter::DgcnnSegmenter(const PointModelConfig& c, const DgcnnSegmenterWidths& w) : config_(c) {
  GEOGRAD_CHECK(c.num_classes > 0 && c.k > 0 && c.emb_dims > 0 && c.num_categories >= 0, "DgcnnSegmenter: num_classes (",
                c.num_classes, "), k (", c.k, ") and emb_dims (", c.emb_dims, ") must be positive");
  GEOGRAD_CHECK(w.edge > 0 && w.head1 > 0 && w.head2 > 0, "DgcnnSegmenter: widths must be positive");
  const int64_t in = 3 + c.input_features, e = w.edge, local = 3 * e;
  const int64_t global = c.emb_dims + (c.num_categories > 0 ? 64 : 0);
  const int64_t shapes[8][2] = {{2 * in, e}, {e, e}, {2 * e, e}, {e, e}, {2 * e, e},
                                {local, c.emb_dims}, {global + local, w.head1}, {w.head1, w.head2}};
  for (int l = 0; l < 8; ++l) conv_[l] = conv_bn(l + 1, shapes[l][0], shapes[l][1]);
  if (c.num_categories > 0) category_ = conv_bn("conv_category", "bn_category", c.num_categories, 64);
  dp1_ = register_module("dp1", std::make_shared<nn::Dropout>(c.dropout));
  conv9_ = register_module("conv9", std::make_shared<nn::Linear>(w.head2, c.num_classes, false));
}

Tensor DgcnnSegmenter::forward(const PointBatch& batch) {
  const Tensor x0 = point_input(batch, config_, "DgcnnSegmenter");
  const int64_t B = x0.size(0);
  const int k = config_.k;
  const Tensor x1 = edge_conv2(x0, points::knn(batch.xyz, k), conv_[0], conv_[1]);
  const Tensor x2 = edge_conv2(x1, points::knn(x1, k), conv_[2], conv_[3]);
  const Tensor x3 = edge_conv(x2, points::knn(x2, k), conv_[4]);
  const Tensor local = concat({x1, x2, x3}, 2);  // (B, N, 3 * edge width)
  Tensor global = max(conv_[5](local), {1});    // (B, emb_dims)
  if (config_.num_categories > 0) {
    const Tensor& cat = batch.category;
    GEOGRAD_CHECK_SHAPE(cat.defined() && cat.dim() == 2 && cat.size(0) == B && cat.size(1) == config_.num_categories,
                        "DgcnnSegmenter: the config takes a one-hot category (B, ", config_.num_categories,
                        ") = (", B, ", ", config_.num_categories, "), got ",
                        cat.defined() ? cat.shape().str() : "undefined");
    global = concat({global, category_(cat.to(global.dtype()))}, 1);
  }
  // conv7 on every point's [global, local] (the reference tiles global over the points).
  const Tensor z7 = linear_of_tiled(global, local, conv_[6].weight());
  const Tensor h = (*dp1_)(conv_[7](bn_lrelu(z7, *conv_[6].bn)));
  return (*conv9_)(h);
}

}  // namespace geograd::models::dgcnn
