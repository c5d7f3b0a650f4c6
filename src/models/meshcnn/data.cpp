#include "geograd/models/meshcnn/data.h"

#include <cstring>
#include <filesystem>
#include <unordered_map>

#include "geograd/core/parallel.h"
#include "geograd/io/labels.h"
#include "geograd/mesh/meshcnn_prepare.h"

namespace geograd::models::meshcnn {

mesh::PreparedMesh prepare_for(const std::string& path, const NetConfig& config, const mesh::AugmentOptions& augment,
                           Rng* rng) {
  mesh::PrepareOptions opt;
  opt.mode = config.feature_mode;
  opt.augment = augment;
  return mesh::prepare_mesh(path, opt, rng);
}

MeshInput make_input(const mesh::PreparedMesh& prepared, const mesh::FeatureStats& stats) {
  MeshInput in;
  in.num_edges = prepared.num_edges();
  in.features = mesh::standardize_features(prepared.features, stats, prepared.mesh.source);
  in.topology = mesh::make_topology(prepared.mesh);
  return in;
}

MeshInput prepare_input(const std::string& path, const NetConfig& config, const mesh::FeatureStats& stats,
                        const mesh::AugmentOptions& augment, Rng* rng) {
  return make_input(prepare_for(path, config, augment, rng), stats);
}

std::vector<int32_t> face_edge_ids(const mesh::EdgeMesh& m) {
  std::unordered_map<int64_t, int32_t> id;
  const int64_t V = m.num_vertices();
  auto key = [V](int64_t a, int64_t b) { return a < b ? a * V + b : b * V + a; };
  for (int64_t e = 0; e < m.num_edges(); ++e) id[key(m.edges[2 * e], m.edges[2 * e + 1])] = static_cast<int32_t>(e);
  std::vector<int32_t> out(m.faces.size());
  for (int64_t f = 0; f < m.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) {
      const auto it = id.find(key(m.faces[3 * f + k], m.faces[3 * f + (k + 1) % 3]));
      GEOGRAD_CHECK(it != id.end(), m.source, ": face ", f, " has a side that is not an edge");
      out[3 * f + k] = it->second;
    }
  return out;
}

namespace {
// A sample's example but for its input features, which need the statistics:
// `features` receives the raw ones (E x 5).
MeshExample prepare_example(const Sample& s, const Dataset& listing, const NetConfig& config,
                            std::vector<double>& features) {
  mesh::PreparedMesh prepared = prepare_for(s.path, config);
  MeshExample ex;
  ex.name = s.name;
  ex.path = s.path;
  ex.label = s.label;
  ex.clean.num_edges = prepared.num_edges();
  ex.clean.topology = mesh::make_topology(prepared.mesh);
  features = std::move(prepared.features);
  ex.edge_areas = prepared.mesh.edge_areas;
  ex.warnings = prepared.warnings;
  if (config.task == Task::Segmentation) {
    ex.face_edges = face_edge_ids(prepared.mesh);
    ex.edge_labels = io::read_eseg(s.seg_path, listing.label_offset, listing.num_classes());
    GEOGRAD_CHECK(static_cast<int64_t>(ex.edge_labels.size()) == ex.clean.num_edges, s.seg_path, " has ",
                  ex.edge_labels.size(), " labels but ", s.path, " has ", ex.clean.num_edges, " edges");
    if (!s.sseg_path.empty()) {
      int64_t columns = 0;
      const std::vector<float> soft = io::read_seseg(s.sseg_path, columns);
      GEOGRAD_CHECK(static_cast<int64_t>(soft.size()) == ex.clean.num_edges * columns, s.sseg_path, " has ",
                    soft.size() / std::max<int64_t>(columns, 1), " rows but ", s.path, " has ",
                    ex.clean.num_edges, " edges");
      ex.soft_columns = columns;
      ex.soft_labels.resize(soft.size());
      for (size_t i = 0; i < soft.size(); ++i) ex.soft_labels[i] = soft[i] > 0;
    }
  }
  return ex;
}
}  // namespace

MeshSplit::MeshSplit(const Dataset& listing, const NetConfig& config, const mesh::FeatureStats& stats)
    : MeshSplit(listing, config, &stats) {}

MeshSplit::MeshSplit(const Dataset& listing, const NetConfig& config) : MeshSplit(listing, config, nullptr) {}

MeshSplit::MeshSplit(const Dataset& listing, const NetConfig& config, const mesh::FeatureStats* stats)
    : config_(config), examples_(listing.samples.size()), cache_(listing.samples.size()),
      fresh_(listing.samples.size()) {
  std::vector<std::vector<double>> features(examples_.size());
  parallel_for_each(size(), [&](int64_t i) {
    examples_[i] = prepare_example(listing.samples[i], listing, config, features[i]);
  });
  if (stats) {
    stats_ = *stats;
  } else {
    std::vector<std::string> sources;
    for (const MeshExample& ex : examples_) sources.push_back(ex.clean.topology.source);
    stats_ = mesh::feature_stats(features, sources, config.ninput_edges, config.feature_mode);
  }
  parallel_for_each(size(), [&](int64_t i) {
    MeshInput& in = examples_[i].clean;
    in.features = mesh::standardize_features(features[i], stats_, in.topology.source);
  });
}

const MeshInput& MeshSplit::training_variant(int64_t i, int epoch, const TrainRecipe& recipe, uint64_t seed,
                                             bool fresh) {
  if (!recipe.augment.any()) return examples_[i].clean;
  const uint64_t mesh_seed = seed_of_mesh(seed, i);
  if (fresh) {
    Rng rng(hash_draw(mesh_seed, static_cast<uint64_t>(epoch)));
    fresh_[i] = prepare_input(examples_[i].path, config_, stats_, recipe.augment, &rng);
    return fresh_[i];
  }
  const int k = cached_index(mesh_seed, epoch, recipe);
  return k == 0 ? examples_[i].clean : cached_variant(i, k, recipe, mesh_seed);
}

uint64_t MeshSplit::seed_of_mesh(uint64_t seed, int64_t i) { return hash_draw(seed, static_cast<uint64_t>(i)); }

int MeshSplit::cached_index(uint64_t mesh_seed, int epoch, const TrainRecipe& recipe) {
  if (recipe.num_aug <= 1) return 0;
  return static_cast<int>(hash_draw(mesh_seed ^ 0xa5a5a5a5ull, static_cast<uint64_t>(epoch)) % recipe.num_aug);
}

const MeshInput& MeshSplit::cached_variant(int64_t i, int k, const TrainRecipe& recipe, uint64_t mesh_seed) {
  std::vector<MeshInput>& slots = cache_[i];
  if (slots.empty()) slots.resize(recipe.num_aug);
  if (slots[k].features.empty()) {
    Rng rng(hash_draw(mesh_seed, static_cast<uint64_t>(k)));
    slots[k] = prepare_input(examples_[i].path, config_, stats_, recipe.augment, &rng);
  }
  return slots[k];
}

std::string MeshSplit::repair_summary() const {
  int64_t repaired = 0;
  const std::string* first = nullptr;
  for (const MeshExample& ex : examples_) {
    if (ex.warnings.empty()) continue;
    ++repaired;
    if (!first) first = &ex.warnings.front();
  }
  if (!first) return "";
  return std::to_string(repaired) + " of " + std::to_string(size()) +
         " meshes were repaired as the reference repairs them; the first: " + *first;
}

void MeshSplit::build_variants(const TrainRecipe& recipe, uint64_t seed, int first_epoch, int last_epoch) {
  if (!recipe.augment.any() || recipe.num_aug <= 1) return;
  parallel_for(size(), 1, [&](int64_t b, int64_t e) {
    for (int64_t i = b; i < e; ++i) {
      const uint64_t mesh_seed = seed_of_mesh(seed, i);
      for (int epoch = first_epoch; epoch <= last_epoch; ++epoch) {
        const int k = cached_index(mesh_seed, epoch, recipe);
        if (k > 0) cached_variant(i, k, recipe, mesh_seed);
      }
    }
  });
}

int64_t MeshSplit::variants_built() const {
  int64_t n = 0;
  for (const std::vector<MeshInput>& slots : cache_)
    for (const MeshInput& v : slots) n += !v.features.empty();
  return n;
}

Dataset list_split(const NetConfig& config, const std::string& root, const std::string& split,
                   const std::string& cache_dir) {
  if (config.task == Task::Classification) return list_classification(root, split);
  namespace fs = std::filesystem;
  const bool soft = fs::is_directory(fs::path(root) / "sseg") || fs::is_regular_file(fs::path(root) / "sseg.tar.xz");
  return list_segmentation(root, split, soft ? unpack_sseg(root, cache_dir) : "");
}

MeshBatch make_batch(const std::vector<const MeshInput*>& inputs, int64_t ninput_edges) {
  const int64_t B = static_cast<int64_t>(inputs.size());
  MeshBatch batch;
  batch.x = Tensor::empty({B, ninput_edges, mesh::kEdgeFeatureChannels});
  float* dst = batch.x.data<float>();
  const size_t per_mesh = static_cast<size_t>(ninput_edges) * mesh::kEdgeFeatureChannels;
  for (int64_t b = 0; b < B; ++b) {
    GEOGRAD_CHECK(inputs[b]->features.size() == per_mesh, inputs[b]->topology.source, ": features were prepared for ",
                  inputs[b]->features.size() / mesh::kEdgeFeatureChannels, " edges, the batch has ", ninput_edges);
    std::memcpy(dst + b * per_mesh, inputs[b]->features.data(), per_mesh * sizeof(float));
    batch.meshes.push_back(inputs[b]->topology);
  }
  return batch;
}

}  // namespace geograd::models::meshcnn
