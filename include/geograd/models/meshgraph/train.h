#pragma once
// Training a vertex segmenter on a MeshCNN-layout segmentation folder
// (<root>/{train,test}/*.obj, <root>/seg/*.eseg): the preset's network and recipe
// (epochs, batch, lr, seed, width, blocks and rotation overridable), Adam with the
// step decay, per-vertex cross-entropy (vertices without a label ignored), and the
// shared trainer (progress, metrics.jsonl, curves, best/last checkpoints, resume,
// stop_after). Test metrics per epoch: face_accuracy (also as "accuracy", which
// picks the best checkpoint) and vertex_accuracy.
#include <vector>

#include "geograd/models/meshgraph/config.h"
#include "geograd/models/train_request.h"
#include "geograd/train/trainer.h"

namespace geograd::models::meshgraph {

// The options of TrainRequest::options it reads: rotate, width, blocks.
const std::vector<OptionSpec>& train_options();

// The preset with the request's overrides applied (and checked).
MeshGraphPreset resolve_preset(const TrainRequest& request);

train::TrainSummary train_meshgraph(const TrainRequest& request);

}  // namespace geograd::models::meshgraph
