#include "geograd/models/pointcloud/model_file.h"

#include "geograd/core/error.h"
#include "geograd/models/checkpoint_config.h"
#include "geograd/nn/checkpoint.h"
#include "geograd/models/pointcloud/config_json.h"

namespace geograd::models::pointcloud {

void save_point_model(const std::string& path, const PointModel& model, const std::map<std::string, std::string>& extra,
                      const std::map<std::string, Tensor>& optimizer_state) {
  io::CheckpointInfo base = model.info;
  base.extra["num_points"] = std::to_string(model.config.num_points);
  base.extra["task"] = task_code(model.config.task);
  nn::save_checkpoint(path, *model.net,
                      checkpoint_info(base, model.config.architecture, to_json(model.config), model.class_names,
                                      model.preset, extra),
                      optimizer_state);
}

PointModel load_point_model(const std::string& path, std::map<std::string, Tensor>* optimizer_state,
                            const NetworkBuilder& build) {
  const io::CheckpointInfo info = io::read_checkpoint_info(path);
  GEOGRAD_CHECK_AS(IoError, is_point_architecture(info.architecture), path,
                   ": not a point-model checkpoint (architecture '", info.architecture, "')");
  PointModel m;
  m.config = parse_checkpoint_config(path, info, config_from_json);
  check_checkpoint_metadata(path, info, m.config.architecture, m.config.num_classes);
  m.net = nn::build_for_checkpoint(path, [&] { return build(m.config); });
  m.info = nn::load_checkpoint(path, *m.net, optimizer_state);
  m.class_names = info.class_names;
  m.preset = preset_of(info);
  return m;
}

}  // namespace geograd::models::pointcloud
