#pragma once
// Training a point model on a dataset folder (layouts in models/pointcloud/data.h):
// the preset's network and recipe (epochs, batch, lr, points, k and seed
// overridable, normals as input on request), the recipe's optimiser and
// schedule, and the shared trainer (progress, metrics.jsonl, curves, best/last
// checkpoints, resume, stop_after).
//   cls loss: cross-entropy with the recipe's label smoothing + auxiliary_loss()
//   seg loss: per-point cross-entropy + auxiliary_loss()
// Test metrics per epoch: accuracy and mean_class_accuracy (cls), accuracy (per
// point) and miou (seg); "accuracy" picks the best checkpoint.
// A training batch of one cloud is skipped (BatchNorm needs two values per
// channel; the references drop incomplete batches altogether).
#include <string>

#include "geograd/models/pointcloud/factory.h"
#include "geograd/models/pointcloud/presets.h"
#include "geograd/models/train_request.h"
#include "geograd/train/trainer.h"

namespace geograd::models::pointcloud {

// The options of models::TrainRequest::options it reads (`geograd train`'s
// point-model flags): points, k, rotate, normals.
const std::vector<models::OptionSpec>& train_options();

// The preset with the request's overrides applied (checked: positive values, k <= points).
PointPreset resolve_preset(const models::TrainRequest& request);

// DGCNN's smoothing (1 - eps on the true class, eps / (C - 1) on each other)
// expressed as torch's label_smoothing (1 - e + e / C, e / C): e = eps C / (C - 1).
double torch_label_smoothing(double dgcnn_eps, int num_classes);
// The recipe's BatchNorm momentum in epoch `epoch` (0-based), set on every
// BatchNorm at the start of each epoch when the recipe decays it.
double bn_momentum_at(const PointRecipe& recipe, int epoch);

train::TrainSummary train_points(const models::TrainRequest& request,
                                 const NetworkBuilder& build = make_point_network);

}  // namespace geograd::models::pointcloud
