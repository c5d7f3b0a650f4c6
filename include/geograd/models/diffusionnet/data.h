#pragma once
// DiffusionNet's data: every mesh read once, centred on its vertex mean and scaled
// to unit radius (the reference's normalize_positions), with its operators (128
// eigenpairs, gradient operators) from the on-disk operator cache
// (spectral/operator_cache.h), so a second run, or a second epoch, computes none.
// Layouts: models/dataset.h's MeshCNN classification and segmentation folders.
// Segmentation labels are per face, as the reference trains on the original
// human-segmentation benchmark's face labels. The MeshCNN-format human_seg in
// ../shared/data carries only edge labels (.eseg); faces take the protocol of
// models/pointcloud/data.h: the majority of a face's three edge labels (all
// different: the smallest), MeshCNN's own face metric, over the faces MeshCNN
// keeps (non-manifold ones dropped, with a warning).
#include <cstdint>
#include <string>
#include <vector>

#include "geograd/core/random.h"
#include "geograd/models/dataset.h"
#include "geograd/models/diffusionnet/config.h"

namespace geograd::models::diffusionnet {

struct MeshExample {
  std::string path, name;
  int32_t label = -1;                // classification: class index
  std::vector<int32_t> face_labels;  // segmentation: one per face of `faces`
  std::vector<double> vertices;      // V x 3, normalised
  std::vector<int32_t> faces;        // F x 3
  Tensor face_index;                 // (3F) int32: `faces` for the face read-out
  Tensor xyz;                        // (V, 3) float32, normalised
  Tensor hks;                        // (V, S) float32, with Input::Hks
  spectral::OperatorTensors operators;  // float32
  bool cached = false;               // the operators came from the cache
  std::vector<std::string> warnings;  // what reading the mesh repaired
};

struct LoadOptions {
  ModelConfig config;
  std::string cache_dir;  // the operator cache
};

// The default operator cache: <system temp dir>/geograd-diffusionnet-operators.
std::string default_cache_dir();

// One mesh file; errors name the file.
MeshExample load_mesh(const std::string& path, const LoadOptions& options);
// A segmentation mesh and its .eseg file (labels minus offset, in [0, num_classes)).
MeshExample load_labelled_mesh(const std::string& path, const std::string& eseg_path, int32_t label_offset,
                               int64_t num_classes, const LoadOptions& options);
// The files of a split ("train" or "test") in the layout of the config's task.
Dataset list_split(const ModelConfig& config, const std::string& root, const std::string& split);
// Every sample of a listing, in parallel (the first failing file's error is thrown).
std::vector<MeshExample> load_split(const Dataset& listing, const LoadOptions& options);

// The network's input for one mesh: the HKS, or the positions, rotated uniformly
// at random when `rotate` is given (the operators stay those of the unrotated
// mesh, as in the reference, which rotates after precomputing them).
Tensor input_features(const MeshExample& example, const ModelConfig& config, Rng* rotate = nullptr);

}  // namespace geograd::models::diffusionnet
