#include "geograd/models/meshcnn/model_file.h"

#include <cmath>

#include "geograd/core/error.h"
#include "geograd/nn/checkpoint.h"

namespace geograd::models::meshcnn {

void save_model(const std::string& path, const MeshModel& model, const std::map<std::string, std::string>& extra,
                const std::map<std::string, Tensor>& optimizer_state) {
  io::CheckpointInfo info = model.info;
  info.architecture = kArchitecture;
  info.config_json = to_json(model.net->config());
  info.class_names = model.class_names;
  info.normalization = {{"mean", {model.stats.mean.begin(), model.stats.mean.end()}},
                        {"std", {model.stats.std.begin(), model.stats.std.end()}}};
  for (const auto& [k, v] : extra) info.extra[k] = v;
  nn::save_checkpoint(path, *model.net, info, optimizer_state);
}

MeshModel load_model(const std::string& path, std::map<std::string, Tensor>* optimizer_state) {
  const io::CheckpointInfo info = io::read_checkpoint_info(path);
  GEOGRAD_CHECK_AS(IoError, info.architecture == kArchitecture, path, ": not a MeshCNN checkpoint (architecture '",
                   info.architecture, "')");
  MeshModel m;
  NetConfig config;
  try {
    config = net_config_from_json(info.config_json);
  } catch (const Error& e) {
    throw IoError(path + ": " + e.what());
  }
  GEOGRAD_CHECK_AS(IoError, static_cast<int64_t>(info.class_names.size()) == config.nclasses, path, ": ",
                   info.class_names.size(), " class names for ", config.nclasses, " classes");
  const auto mean = info.normalization.find("mean"), stdv = info.normalization.find("std");
  GEOGRAD_CHECK_AS(IoError,
                   mean != info.normalization.end() && stdv != info.normalization.end() &&
                       mean->second.size() == mesh::kEdgeFeatureChannels &&
                       stdv->second.size() == mesh::kEdgeFeatureChannels,
                   path, ": the normalisation statistics (5 means and 5 stds) are missing");
  for (int c = 0; c < mesh::kEdgeFeatureChannels; ++c) {
    GEOGRAD_CHECK_AS(IoError, std::isfinite(mean->second[c]) && std::isfinite(stdv->second[c]) && stdv->second[c] > 0,
                     path, ": the normalisation statistics of feature ", c, " are not finite with a positive std");
    m.stats.mean[c] = mean->second[c], m.stats.std[c] = stdv->second[c];
  }
  m.stats.ninput_edges = config.ninput_edges;
  m.stats.mode = config.feature_mode;
  m.net = nn::build_for_checkpoint(path, [&] { return make_network(config); });
  m.info = nn::load_checkpoint(path, *m.net, optimizer_state);
  m.class_names = info.class_names;
  return m;
}

}  // namespace geograd::models::meshcnn
