#pragma once
// Named point-model configurations, each with the training recipe of the
// reference implementation it follows (the authors' code of DGCNN, PointNet and
// PointNet++; the `reference` field says which repository and script). Every
// recipe value the CLI exposes (epochs, batch, lr, points, k, seed) can be
// overridden per run.
#include <string>
#include <vector>

#include "geograd/models/pointcloud/config.h"

namespace geograd::models::pointcloud {

// Per-cloud augmentation of the training split, drawn fresh every epoch, in
// this order (the order of the references' providers):
//   rotation:   None; Up: about the up axis (y) by U[0, 2 pi); So3: uniform over all
//               rotations (for data without a common orientation, e.g. human_seg)
//   scale:      U[scale_lo, scale_hi], one factor per axis (per_axis) or one per cloud
//   translate:  U[-translate, translate] per axis
//   jitter:     per point and axis N(0, jitter_sigma^2) clipped to +-jitter_clip
//   shuffle:    random point order
// Normals are rotated with the points; scaling and jitter leave them alone.
enum class Rotation { None, Up, So3 };
Rotation parse_rotation(const std::string& name);  // "none", "up", "so3"; throws otherwise

struct PointAugment {
  Rotation rotation = Rotation::None;
  double scale_lo = 1, scale_hi = 1;
  bool scale_per_axis = false;
  double translate = 0;
  double jitter_sigma = 0, jitter_clip = 0;
  bool shuffle = false;
};

struct PointRecipe {
  std::string optimizer = "adam";  // "sgd" (with momentum) or "adam"
  double lr = 1e-3, momentum = 0, weight_decay = 0;
  // "cosine": cosine annealing from lr to eta_min over the epochs;
  // "step":   lr * gamma^floor(epoch / step_size), never below lr_floor.
  std::string schedule = "step";
  double eta_min = 0;
  int step_size = 20;
  double gamma = 0.7, lr_floor = 0;
  int epochs = 250, batch_size = 32;
  // DGCNN's smoothing: target (1 - eps) on the true class, eps / (C - 1) on each other.
  double label_smoothing = 0;
  // BatchNorm momentum (torch's: the new batch's weight) for epoch e:
  // bn_momentum * bn_momentum_gamma^floor(e / step_size), never below
  // bn_momentum_floor; gamma 1 leaves every layer at its own momentum (0.1).
  double bn_momentum = 0.1, bn_momentum_gamma = 1, bn_momentum_floor = 0.01;
  // Xavier-normal weights and zero biases for the set abstractions' shared MLPs
  // (the Conv2d layers that yanx27's train_partseg.py re-initialises).
  bool xavier_set_abstractions = false;
  PointAugment augment;
};

struct PointPreset {
  std::string name;       // "dgcnn-cls", ...
  std::string summary;    // one line for --help
  std::string reference;  // which code and settings the recipe follows
  PointModelConfig config;  // num_classes is filled from the data
  PointRecipe recipe;
};

const std::vector<PointPreset>& point_presets();
// Throws geograd::Error listing the known names.
const PointPreset& find_point_preset(const std::string& name);

}  // namespace geograd::models::pointcloud
