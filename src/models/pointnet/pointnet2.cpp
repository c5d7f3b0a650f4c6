#include "geograd/models/pointnet/pointnet2.h"

#include <initializer_list>

#include "geograd/models/pointnet/blocks.h"
#include "geograd/nn/linear.h"
#include "geograd/ops/elementwise.h"
#include "geograd/ops/shape.h"

namespace geograd::models::pointnet {

namespace {

void check_config(const pointcloud::PointModelConfig& c, const char* who) {
  GEOGRAD_CHECK(c.num_classes > 0, who, ": num_classes must be positive, got ", c.num_classes);
  GEOGRAD_CHECK(c.input_features >= 0 && c.num_categories >= 0, who,
                ": input_features and num_categories must not be negative");
  GEOGRAD_CHECK(c.dropout >= 0 && c.dropout < 1, who, ": dropout must be in [0, 1), got ", c.dropout);
}

// The widths a network uses must each list at least one layer.
void check_widths(std::initializer_list<const std::vector<int64_t>*> used, const char* who) {
  for (const auto* v : used)
    GEOGRAD_CHECK(!v->empty(), who, ": every set abstraction, feature propagation and the head need a width");
}

PointSet level0(const pointcloud::PointBatch& batch) { return {batch.xyz, batch.features}; }

}  // namespace

PointNet2Classifier::PointNet2Classifier(const pointcloud::PointModelConfig& config, const PointNet2Widths& w)
    : config_(config) {
  check_config(config, "PointNet2Classifier");
  if (config.architecture == "pointnet2_ssg") check_widths({&w.sa1, &w.sa2}, "PointNet2Classifier");
  check_widths({&w.sa3}, "PointNet2Classifier");
  const int np1 = scaled_npoint(512, config.num_points), np2 = scaled_npoint(128, config.num_points);
  const int64_t F = config.input_features;
  if (config.architecture == "pointnet2_ssg") {
    sa1_ = register_module("sa1", std::make_shared<SetAbstraction>(np1, std::vector<GroupScale>{{0.2, 32, w.sa1}}, F));
    sa2_ = register_module("sa2", std::make_shared<SetAbstraction>(np2, std::vector<GroupScale>{{0.4, 64, w.sa2}},
                                                                   sa1_->out_channels));
  } else {
    GEOGRAD_CHECK(config.architecture == "pointnet2_msg", "PointNet2Classifier: architecture must be pointnet2_ssg or ",
                  "pointnet2_msg, got '", config.architecture, "'");
    sa1_ = register_module("sa1", std::make_shared<SetAbstraction>(
                                      np1,
                                      std::vector<GroupScale>{{0.1, 16, {32, 32, 64}},
                                                              {0.2, 32, {64, 64, 128}},
                                                              {0.4, 128, {64, 96, 128}}},
                                      F));
    sa2_ = register_module("sa2", std::make_shared<SetAbstraction>(
                                      np2,
                                      std::vector<GroupScale>{{0.2, 32, {64, 64, 128}},
                                                              {0.4, 64, {128, 128, 256}},
                                                              {0.8, 128, {128, 128, 256}}},
                                      sa1_->out_channels));
  }
  sa3_ = register_module("sa3", std::make_shared<SetAbstraction>(w.sa3, sa2_->out_channels));
  std::vector<int64_t> head = with_input(sa3_->out_channels, w.head);
  head.push_back(config.num_classes);
  head_ = register_module("head", fc_head(head, config.dropout));
}

Tensor PointNet2Classifier::forward(const pointcloud::PointBatch& batch) {
  check_batch(batch, config_, "PointNet2Classifier");
  const PointSet l3 = sa3_->forward(sa2_->forward(sa1_->forward(level0(batch))));
  return run_mlp(*head_, squeeze(l3.features, 1));  // (B, 1, C) -> (B, C)
}

PointNet2Segmenter::PointNet2Segmenter(const pointcloud::PointModelConfig& config, const PointNet2Widths& w)
    : config_(config) {
  check_config(config, "PointNet2Segmenter");
  check_widths({&w.sa1, &w.sa2, &w.sa3, &w.fp3, &w.fp2, &w.fp1, &w.seg_head}, "PointNet2Segmenter");
  const int np1 = scaled_npoint(512, config.num_points), np2 = scaled_npoint(128, config.num_points);
  const int64_t F = config.input_features;
  sa1_ = register_module("sa1", std::make_shared<SetAbstraction>(np1, std::vector<GroupScale>{{0.2, 64, w.sa1}}, F));
  sa2_ = register_module("sa2", std::make_shared<SetAbstraction>(np2, std::vector<GroupScale>{{0.4, 64, w.sa2}},
                                                                 sa1_->out_channels));
  sa3_ = register_module("sa3", std::make_shared<SetAbstraction>(w.sa3, sa2_->out_channels));
  fp3_ = register_module("fp3", std::make_shared<FeaturePropagation>(sa3_->out_channels + sa2_->out_channels, w.fp3));
  fp2_ = register_module("fp2", std::make_shared<FeaturePropagation>(fp3_->out_channels + sa1_->out_channels, w.fp2));
  fp1_ = register_module("fp1", std::make_shared<FeaturePropagation>(
                                    fp2_->out_channels + config.num_categories + 3 + F, w.fp1));
  head_ = register_module("head", shared_mlp(with_input(fp1_->out_channels, w.seg_head), config.dropout));
  out_ = register_module("out", std::make_shared<nn::Linear>(w.seg_head.back(), config.num_classes));
}

Tensor PointNet2Segmenter::forward(const pointcloud::PointBatch& batch) {
  check_batch(batch, config_, "PointNet2Segmenter");
  const PointSet l0 = level0(batch), l1 = sa1_->forward(l0), l2 = sa2_->forward(l1), l3 = sa3_->forward(l2);
  Tensor f2 = fp3_->forward(l2.xyz, l2.features, l3.xyz, l3.features);
  Tensor f1 = fp2_->forward(l1.xyz, l1.features, l2.xyz, f2);
  // Level-0 skip: [one-hot category tiled to every point, xyz, features].
  std::vector<Tensor> skip;
  if (config_.num_categories > 0)
    skip.push_back(unsqueeze(batch.category, 1) + Tensor::zeros(Shape{1, batch.xyz.size(1), 1}, batch.xyz.dtype()));
  skip.push_back(append_features(batch.xyz, batch));
  Tensor f0 = fp1_->forward(l0.xyz, concat(skip, -1), l1.xyz, f1);
  return out_->forward(run_mlp(*head_, f0));
}

}  // namespace geograd::models::pointnet
