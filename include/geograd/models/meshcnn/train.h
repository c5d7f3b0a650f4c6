#pragma once
// Training a MeshCNN model on a dataset folder in MeshCNN's layout: statistics
// over the training split, the preset's network and recipe (every value
// overridable), Adam with the reference's constant-then-linear-decay schedule,
// and the shared trainer (progress, metrics.jsonl, curves, best/last checkpoints).
#include <string>

#include "geograd/models/meshcnn/config.h"
#include "geograd/models/train_request.h"
#include "geograd/train/trainer.h"

namespace geograd::models::meshcnn {

// The options of models::TrainRequest::options it reads (`geograd train`'s
// MeshCNN flags): decay-epochs, num-aug, flip-edges, slide-verts, scale-verts,
// ncf, pool-res, resblocks, fresh-augment, features, pool, cache.
const std::vector<models::OptionSpec>& train_options();

train::TrainSummary train_meshcnn(const models::TrainRequest& request);

}  // namespace geograd::models::meshcnn
