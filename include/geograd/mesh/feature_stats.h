#pragma once
// Normalisation statistics of MeshCNN's edge features, the reference's way
// (data/base_dataset.py): over the training split, without augmentation, each
// mesh's (E, 5) features are zero-padded to (ninput_edges, 5); per channel, the
// mean and the POPULATION std over those ninput_edges rows are taken, and both
// are averaged over the meshes (a mean of per-mesh stds, not a pooled std).
// The network input is then (padded - mean) / std, so padded rows become
// -mean / std, not 0. A mesh with more than ninput_edges edges is an error (the
// reference crashes in np.pad).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "geograd/mesh/edge_features.h"

namespace geograd::mesh {

struct FeatureStats {
  std::array<double, kEdgeFeatureChannels> mean{};
  std::array<double, kEdgeFeatureChannels> std{};
  int64_t ninput_edges = 0;
  int64_t meshes = 0;
  FeatureMode mode = FeatureMode::Parity;
};

// One mesh's padded mean and std; features: E x 5. `source` names it in errors.
void padded_mean_std(const std::vector<double>& features, int64_t ninput_edges, const std::string& source,
                     double* mean, double* std);

// Averages the padded statistics of prepared meshes, in the order given:
// features[i] (E x 5) is the mesh sources[i] names.
FeatureStats feature_stats(const std::vector<std::vector<double>>& features, const std::vector<std::string>& sources,
                           int64_t ninput_edges, FeatureMode mode);
// Reads and prepares every file (in parallel over files; the result does not
// depend on the thread count), then feature_stats in file order.
FeatureStats compute_feature_stats(const std::vector<std::string>& paths, int64_t ninput_edges,
                                   FeatureMode mode = FeatureMode::Parity);

// features: E x 5 -> (ninput_edges, 5) floats, (padded - mean) / std.
std::vector<float> standardize_features(const std::vector<double>& features, const FeatureStats& stats,
                                        const std::string& source);

}  // namespace geograd::mesh
