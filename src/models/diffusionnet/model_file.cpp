#include "geograd/models/diffusionnet/model_file.h"

#include "geograd/core/error.h"
#include "geograd/nn/checkpoint.h"

namespace geograd::models::diffusionnet {

void save_model(const std::string& path, const DiffusionNetModel& model, const std::map<std::string, std::string>& extra,
                const std::map<std::string, Tensor>& optimizer_state) {
  io::CheckpointInfo info = model.info;
  info.architecture = kArchitecture;
  info.config_json = to_json(model.config);
  info.class_names = model.class_names;
  info.extra["preset"] = model.preset;
  for (const auto& [k, v] : extra) info.extra[k] = v;
  nn::save_checkpoint(path, *model.net, info, optimizer_state);
}

DiffusionNetModel load_model(const std::string& path, std::map<std::string, Tensor>* optimizer_state) {
  const io::CheckpointInfo info = io::read_checkpoint_info(path);
  GEOGRAD_CHECK_AS(IoError, info.architecture == kArchitecture, path, ": not a DiffusionNet checkpoint (architecture '",
                   info.architecture, "')");
  DiffusionNetModel m;
  try {
    m.config = config_from_json(info.config_json);
  } catch (const Error& e) {
    throw IoError(path + ": " + e.what());
  }
  GEOGRAD_CHECK_AS(IoError, static_cast<int64_t>(info.class_names.size()) == m.config.net.out_channels, path, ": ",
                   info.class_names.size(), " class names for ", m.config.net.out_channels, " outputs");
  m.net = nn::build_for_checkpoint(path, [&] { return std::make_unique<DiffusionNet>(m.config.net); });
  m.info = nn::load_checkpoint(path, *m.net, optimizer_state);
  m.class_names = info.class_names;
  if (const auto p = info.extra.find("preset"); p != info.extra.end()) m.preset = p->second;
  return m;
}

}  // namespace geograd::models::diffusionnet
