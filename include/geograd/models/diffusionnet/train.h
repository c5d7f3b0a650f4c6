#pragma once
// Training a DiffusionNet preset (config.h's recipes) through the shared loop
// (train/trainer.h): one mesh per step, Adam, lr halved every 50 epochs.
#include <vector>

#include "geograd/models/train_request.h"
#include "geograd/train/trainer.h"

namespace geograd::models::diffusionnet {

// --input xyz|hks and --op-cache DIR.
const std::vector<OptionSpec>& train_options();
train::TrainSummary train_diffusionnet(const TrainRequest& request);

}  // namespace geograd::models::diffusionnet
