// MeshCNN's feature normalisation statistics (rules in feature_stats.h).
#include "geograd/mesh/feature_stats.h"

#include <cmath>

#include "geograd/core/error.h"
#include "geograd/core/parallel.h"
#include "geograd/mesh/meshcnn_prepare.h"

namespace geograd::mesh {

namespace {

constexpr int C = kEdgeFeatureChannels;

int64_t checked_rows(const std::vector<double>& features, int64_t ninput_edges, const std::string& source) {
  const int64_t rows = static_cast<int64_t>(features.size()) / C;
  GEOGRAD_CHECK(ninput_edges > 0, "ninput_edges must be positive, got ", ninput_edges);
  GEOGRAD_CHECK(rows <= ninput_edges, source, ": ", rows, " edges is more than ninput_edges = ", ninput_edges,
                " (raise ninput_edges)");
  return rows;
}

}  // namespace

void padded_mean_std(const std::vector<double>& features, int64_t ninput_edges, const std::string& source,
                     double* mean, double* std) {
  const int64_t rows = checked_rows(features, ninput_edges, source);
  const double n = static_cast<double>(ninput_edges);
  for (int c = 0; c < C; ++c) {
    double sum = 0;
    for (int64_t e = 0; e < rows; ++e) sum += features[C * e + c];
    const double m = sum / n;
    double ss = static_cast<double>(ninput_edges - rows) * m * m;  // the zero padding
    for (int64_t e = 0; e < rows; ++e) ss += (features[C * e + c] - m) * (features[C * e + c] - m);
    mean[c] = m;
    std[c] = std::sqrt(ss / n);
  }
}

FeatureStats feature_stats(const std::vector<std::vector<double>>& features, const std::vector<std::string>& sources,
                           int64_t ninput_edges, FeatureMode mode) {
  GEOGRAD_CHECK(!features.empty(), "feature statistics need at least one training mesh");
  GEOGRAD_CHECK(features.size() == sources.size(), "feature_stats: ", features.size(), " meshes but ",
                sources.size(), " names");
  FeatureStats s;
  s.ninput_edges = ninput_edges;
  s.meshes = static_cast<int64_t>(features.size());
  s.mode = mode;
  double mean[C], std[C];
  for (size_t i = 0; i < features.size(); ++i) {
    padded_mean_std(features[i], ninput_edges, sources[i], mean, std);
    for (int c = 0; c < C; ++c) {
      s.mean[c] += mean[c];
      s.std[c] += std[c];
    }
  }
  for (int c = 0; c < C; ++c) {
    s.mean[c] /= static_cast<double>(s.meshes);
    s.std[c] /= static_cast<double>(s.meshes);
  }
  return s;
}

FeatureStats compute_feature_stats(const std::vector<std::string>& paths, int64_t ninput_edges, FeatureMode mode) {
  std::vector<std::vector<double>> features(paths.size());
  PrepareOptions options;
  options.mode = mode;
  parallel_for_each(static_cast<int64_t>(paths.size()),
                    [&](int64_t i) { features[i] = prepare_mesh(paths[i], options).features; });
  return feature_stats(features, paths, ninput_edges, mode);
}

std::vector<float> standardize_features(const std::vector<double>& features, const FeatureStats& stats,
                                        const std::string& source) {
  const int64_t rows = checked_rows(features, stats.ninput_edges, source);
  for (int c = 0; c < C; ++c) {
    GEOGRAD_CHECK(stats.std[c] > 0, "feature statistics: channel ", c, " has std ", stats.std[c],
                  " (cannot normalise)");
  }
  std::vector<float> out(static_cast<size_t>(C * stats.ninput_edges));
  for (int64_t e = 0; e < stats.ninput_edges; ++e) {
    for (int c = 0; c < C; ++c) {
      const double x = e < rows ? features[C * e + c] : 0.0;
      out[C * e + c] = static_cast<float>((x - stats.mean[c]) / stats.std[c]);
    }
  }
  return out;
}

}  // namespace geograd::mesh
