#pragma once
// A DiffusionNet model's configuration (what its checkpoint records) and the
// presets: the recipes of nmwsharp/diffusion-net's experiments.
//   diffusionnet_shrec_16   classification_shrec11.py: width 64, 4 blocks, no
//                           dropout, global-mean read-out, NLL of log_softmax with
//                           the reference's label smoothing 0.2
//                           (utils.label_smoothing_log_loss: 1 - 0.2 on the class,
//                           0.2 / (n - 1) on each other)
//   diffusionnet_human_seg  human_segmentation_original.py: width 128, 4 blocks,
//                           dropout, per-face read-out, plain NLL
// Both: 128 eigenpairs, HKS input (16 times; the scripts' default, `--input xyz`
// for positions with a random rotation per step), Adam lr 1e-3 halved every 50
// epochs, 200 epochs, one mesh per step, meshes centred and scaled to unit radius.
#include <string>
#include <vector>

#include "geograd/models/diffusionnet/network.h"
#include "geograd/models/task.h"

namespace geograd::models::diffusionnet {

// The per-vertex input: the normalised positions (randomly rotated during
// training, after the operators are computed) or the heat kernel signatures.
enum class Input { Xyz, Hks };
Input parse_input(const std::string& name);  // "xyz", "hks"
const char* input_name(Input input);

struct ModelConfig {
  Task task = Task::Classification;
  Input input = Input::Hks;
  int eigenpairs = 128;
  int hks_times = 16;
  NetworkConfig net;
};

std::string to_json(const ModelConfig& config);
ModelConfig config_from_json(const std::string& text);  // throws Error on a bad config

struct Recipe {
  int epochs = 200;
  double lr = 1e-3;
  int decay_every = 50;
  double decay_rate = 0.5;
  double label_smoothing = 0;  // the reference's: 1 - s on the class, s / (n - 1) elsewhere
  bool rotate = true;          // xyz input: a uniform random rotation per step
};

struct Preset {
  std::string name, summary;
  ModelConfig config;  // num classes (out_channels) and in_channels are set from the data and input
  Recipe recipe;
};

const std::vector<Preset>& presets();
const Preset& find_preset(const std::string& name);  // throws Error listing the presets

// The channels an input gives each vertex.
int64_t input_channels(const ModelConfig& config);

}  // namespace geograd::models::diffusionnet
