#pragma once
// DGCNN (Wang et al., TOG 2019), PyTorch reference (WangYueFt/dgcnn), channels-last.
// The graph is rebuilt in feature space before every EdgeConv layer: kNN with
// k = config.k, the point itself included, no gradient through the indices. The
// first graph is the kNN of xyz (extra input features such as normals only enter
// the edge features; the reference has none).
//
// DgcnnClassifier (the reference's DGCNN class, 1,809,576 parameters for 40
//   classes): EdgeConv 64, 64, 128, 256 (first on 2 * (3 + input_features) edge
//   channels) -> concat 512 -> conv5 emb_dims (no bias) + BN + LReLU -> max || mean
//   over points (2 * emb_dims) -> linear1 512 (no bias) + bn6 + LReLU + dropout ->
//   linear2 256 + bn7 + LReLU + dropout -> linear3 classes.
//
// DgcnnSegmenter follows DGCNN_semseg of the PyTorch port antao97/dgcnn.pytorch
//   (model.py; same names and widths): block 1 = conv1 (2 * C_in -> 64) + conv2 (64 -> 64) on every
//   edge, then max over k; block 2 = conv3 (128 -> 64) + conv4 (64 -> 64); block 3 =
//   conv5 (128 -> 64), one layer; concat x1 x2 x3 (192) -> conv6 emb_dims + BN6 +
//   LReLU -> max over points, repeated at every point, concat with x1 x2 x3 ->
//   conv7 512 + bn7 -> conv8 256 + bn8 (LReLU each) -> dropout(config.dropout) ->
//   conv9 classes (no bias, as the reference).
//   Deviations, stated: the input is xyz (+ config.input_features) rather than the
//   S3DIS 9 channels, and the first graph is the kNN of xyz (the reference's dim9
//   kNN likewise uses only its normalised-xyz channels 6:9); with num_categories > 0 the
//   one-hot category goes through "conv_category.0" (categories -> 64, no bias) +
//   "bn_category" + LReLU and is appended to the global feature, as DGCNN_partseg does
//   with its conv7 (the partseg reference's transform net and 256/256/128 head are
//   not reproduced).
#include <memory>
#include <vector>

#include "geograd/models/dgcnn/blocks.h"
#include "geograd/models/pointcloud/config.h"
#include "geograd/nn/dropout.h"

namespace geograd::models::dgcnn {

using pointcloud::PointBatch;
using pointcloud::PointModelConfig;

// (B, N, 3) xyz with the (B, N, F) extra features appended when the config has them.
Tensor point_input(const PointBatch& batch, const PointModelConfig& config, const char* network);

// Widths beyond the config (the reference's by default; small ones make the golden
// test's files small). With L EdgeConv layers the embedding convolution is
// "conv<L+1>"/"bn<L+1>" and the head's norms "bn<L+2>", "bn<L+3>" (conv5, bn6, bn7
// for the reference's four).
struct DgcnnClassifierWidths {
  std::vector<int64_t> edge = {64, 64, 128, 256};
  int64_t head1 = 512, head2 = 256;
};

class DgcnnClassifier : public DgcnnNetwork {
 public:
  explicit DgcnnClassifier(const PointModelConfig& config, const DgcnnClassifierWidths& widths = {});
  Tensor forward(const PointBatch& batch) override;  // (B, num_classes)
  const PointModelConfig& config() const { return config_; }

 private:
  PointModelConfig config_;
  std::vector<ConvBn> edge_;
  ConvBn embed_;
  std::shared_ptr<nn::Linear> linear1_, linear2_, linear3_;
  std::shared_ptr<nn::BatchNorm> bn6_, bn7_;  // "bn<L+2>", "bn<L+3>"
  std::shared_ptr<nn::Dropout> dp1_, dp2_;
};

// The segmenter's widths beyond the config (the reference's by default): every
// EdgeConv layer's, and conv7's and conv8's.
struct DgcnnSegmenterWidths {
  int64_t edge = 64, head1 = 512, head2 = 256;
};

class DgcnnSegmenter : public DgcnnNetwork {
 public:
  explicit DgcnnSegmenter(const PointModelConfig& config, const DgcnnSegmenterWidths& widths = {});
  Tensor forward(const PointBatch& batch) override;  // (B, N, num_classes)
  const PointModelConfig& config() const { return config_; }

 private:
  PointModelConfig config_;
  ConvBn conv_[8], category_;  // conv1 .. conv8
  std::shared_ptr<nn::Dropout> dp1_;
  std::shared_ptr<nn::Linear> conv9_;  // "conv9": a plain Conv1d in the reference
};

}  // namespace geograd::models::dgcnn
