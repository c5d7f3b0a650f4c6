#pragma once
// MeshCNN configurations: the network (what a checkpoint must record to rebuild
// the model) and the training recipe, with the reference's settings for its
// datasets as named presets (its scripts/*/train.sh).
#include <cstdint>
#include <string>
#include <vector>

#include "geograd/mesh/edge_features.h"
#include "geograd/mesh/mesh_pool.h"
#include "geograd/mesh/meshcnn_prepare.h"
#include "geograd/models/task.h"

namespace geograd::models::meshcnn {

// The norm after each block: the classifier's is a choice (group, batch or
// none); the U-Net's is always instance norm, as the reference hard-codes it.
enum class NormKind { Group, Batch, None, Instance };

struct NetConfig {
  Task task = Task::Classification;
  int64_t ninput_edges = 750;
  std::vector<int64_t> ncf;       // channels per level
  std::vector<int64_t> pool_res;  // edge count after each pool
  int resblocks = 1;
  NormKind norm = NormKind::Group;
  int num_groups = 16;
  int64_t fc_n = 100;      // classifier hidden width
  int64_t nclasses = 0;    // filled from the data
  mesh::FeatureMode feature_mode = mesh::FeatureMode::Parity;
  mesh::PoolMode pool_mode = mesh::PoolMode::parity;
};

struct TrainRecipe {
  int batch_size = 16;
  double lr = 2e-4;
  int niter = 100;        // epochs at the initial lr
  int niter_decay = 100;  // epochs of linear decay to 0 after that
  int num_aug = 20;       // cached augmented variants per training mesh (variant 0 clean)
  mesh::AugmentOptions augment;
  int epochs() const { return niter + niter_decay; }
};

struct Preset {
  std::string name;
  std::string dataset;  // folder name under the shared data
  std::string summary;
  NetConfig net;
  TrainRecipe recipe;
};

const std::vector<Preset>& presets();
// Throws geograd::Error listing the known names.
const Preset& find_preset(const std::string& name);

std::string to_json(const NetConfig& config);
NetConfig net_config_from_json(const std::string& json);  // throws geograd::Error naming the bad field

}  // namespace geograd::models::meshcnn
