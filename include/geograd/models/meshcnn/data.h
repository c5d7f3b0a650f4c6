#pragma once
// MeshCNN datasets in memory: every mesh prepared once (features normalised with
// the training statistics, level-0 topology, labels), training meshes with a
// fixed number of cached augmented variants (the reference's 20, variant 0
// clean) or fresh draws every epoch, and batching into the (B, ninput_edges, 5)
// tensors the networks take.
#include <cstdint>
#include <string>
#include <vector>

#include "geograd/mesh/feature_stats.h"
#include "geograd/mesh/mesh_topology.h"
#include "geograd/mesh/meshcnn_prepare.h"
#include "geograd/models/dataset.h"
#include "geograd/models/meshcnn/config.h"

namespace geograd::models::meshcnn {

// One prepared variant of a mesh.
struct MeshInput {
  mesh::MeshTopology topology;
  std::vector<float> features;     // ninput_edges x 5, normalised (padding = -mean/std)
  int64_t num_edges = 0;
};

struct MeshExample {
  std::string name, path;
  int32_t label = -1;                // classification: class index
  std::vector<int32_t> edge_labels;  // segmentation: E hard labels
  std::vector<uint8_t> soft_labels;  // segmentation: E x soft_columns, 1 where the soft label is > 0 (empty without sseg)
  int64_t soft_columns = 0;
  std::vector<double> edge_areas;    // E, summing to 1 on closed meshes
  std::vector<int32_t> face_edges;   // F x 3 edge ids of each face (for per-face labels)
  std::vector<std::string> warnings;  // the preparation's repairs (faces dropped as the reference drops them, ...)
  MeshInput clean;
};

// Reads and prepares one mesh file with the network's feature mode.
mesh::PreparedMesh prepare_for(const std::string& path, const NetConfig& config, const mesh::AugmentOptions& augment = {},
                               Rng* rng = nullptr);
// The network input of a prepared mesh: features normalised with `stats` and padded.
MeshInput make_input(const mesh::PreparedMesh& prepared, const mesh::FeatureStats& stats);
// Both steps at once.
MeshInput prepare_input(const std::string& path, const NetConfig& config, const mesh::FeatureStats& stats,
                        const mesh::AugmentOptions& augment = {}, Rng* rng = nullptr);
// F x 3 edge ids of the faces of a prepared mesh (edges (v0v1), (v1v2), (v2v0)).
std::vector<int32_t> face_edge_ids(const mesh::EdgeMesh& mesh);

// The samples of one split of a dataset folder in MeshCNN's layout for this task.
// Segmentation soft labels are used when the folder has sseg/ or sseg.tar.xz
// (unpacked under cache_dir); without them only hard-label metrics exist.
Dataset list_split(const NetConfig& config, const std::string& root, const std::string& split,
                   const std::string& cache_dir);

class MeshSplit {
 public:
  // Prepares every sample of `listing` (in parallel). Segmentation needs .eseg
  // files (and .seseg for soft accuracy); a mesh whose label count differs from
  // its edge count is an error naming both files.
  MeshSplit(const Dataset& listing, const NetConfig& config, const mesh::FeatureStats& stats);
  // The training split: normalised with the statistics of its own meshes, taken
  // from the features prepared here (mesh::compute_feature_stats' values).
  MeshSplit(const Dataset& listing, const NetConfig& config);
  const mesh::FeatureStats& stats() const { return stats_; }
  int64_t size() const { return static_cast<int64_t>(examples_.size()); }
  const MeshExample& operator[](int64_t i) const { return examples_[i]; }
  const std::vector<MeshExample>& examples() const { return examples_; }

  // The variant a training step uses: with num_aug > 1, one of num_aug cached
  // variants drawn by (seed, epoch, i) (0 is the clean mesh); with fresh = true a
  // new augmentation each epoch. Safe to call for distinct i in parallel.
  const MeshInput& training_variant(int64_t i, int epoch, const TrainRecipe& recipe, uint64_t seed, bool fresh);
  // Builds now (in parallel) the cached variants that epochs first_epoch ..
  // last_epoch draw: the same ones training_variant would build on first use.
  // Built up front, the long-lived variants do not interleave with a training
  // step's temporaries on the heap, which left glibc's heap fragmented: shrec_16
  // grew to ~8 GB over its 200 epochs, where the variants themselves take
  // ~0.6 GB (68 KB each).
  void build_variants(const TrainRecipe& recipe, uint64_t seed, int first_epoch, int last_epoch);
  int64_t variants_built() const;
  // One line on the repairs the split's meshes needed ("" when none did): how many
  // meshes, and the first mesh's first warning.
  std::string repair_summary() const;

 private:
  // stats: the statistics to normalise with, or null to take them from the split.
  MeshSplit(const Dataset& listing, const NetConfig& config, const mesh::FeatureStats* stats);
  // The seed of mesh i's augmentations.
  static uint64_t seed_of_mesh(uint64_t seed, int64_t i);
  // Which of the num_aug cached variants (0 = clean) a mesh uses in an epoch.
  static int cached_index(uint64_t mesh_seed, int epoch, const TrainRecipe& recipe);
  const MeshInput& cached_variant(int64_t i, int k, const TrainRecipe& recipe, uint64_t mesh_seed);

  NetConfig config_;
  mesh::FeatureStats stats_;
  std::vector<MeshExample> examples_;
  std::vector<std::vector<MeshInput>> cache_;  // per mesh, num_aug slots (empty = not built)
  std::vector<MeshInput> fresh_;               // per mesh, the current epoch's fresh variant
};

struct MeshBatch {
  Tensor x;                                 // (B, ninput_edges, 5) float32
  std::vector<mesh::MeshTopology> meshes;   // level 0
};
MeshBatch make_batch(const std::vector<const MeshInput*>& inputs, int64_t ninput_edges);

}  // namespace geograd::models::meshcnn
