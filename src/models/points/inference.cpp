#include "geograd/models/points/inference.h"

#include <filesystem>

#include "geograd/core/error.h"
#include "geograd/io/point_io.h"
#include "geograd/models/points/data.h"
#include "geograd/models/points/evaluate.h"

namespace geograd::models::points {

namespace fs = std::filesystem;

namespace {
CloudOptions options_of(const PointModel& model) {
  CloudOptions o;
  o.num_points = model.config.num_points;
  o.k = model.config.k;
  o.seed = model.info.seed;
  o.need_normals = model.config.input_features == 3;
  return o;
}
}  // namespace

std::vector<CloudClassification> classify_files(PointModel& model, const std::vector<std::string>& paths,
                                                int batch_size) {
  const PointModelConfig& c = model.config;
  GEOGRAD_CHECK(c.task == "cls", "this model segments point clouds; use `geograd segment`");
  const CloudOptions o = options_of(model);
  const std::vector<PointExample> clouds =
      load_all<PointExample>(paths, [&](const std::string& path) { return load_cloud(path, o); });
  std::vector<const PointExample*> ptrs;
  for (const PointExample& ex : clouds) ptrs.push_back(&ex);
  return classifications(paths, predict(*model.net, ptrs, c, batch_size));
}

CloudSegmentation segment_file(PointModel& model, const std::string& path) {
  const PointModelConfig& c = model.config;
  GEOGRAD_CHECK(c.task == "seg", "this model classifies point clouds; use `geograd classify`");
  CloudOptions o = options_of(model);
  o.keep_original = true;
  const PointExample ex = load_cloud(path, o);
  const Tensor probs = predict(*model.net, {&ex}, c, 1);
  CloudSegmentation s;
  s.path = path;
  s.probabilities = probs.to_vector<float>();
  s.labels = argmax_rows(probs);
  s.points.assign(ex.original_xyz.begin(), ex.original_xyz.end());
  return s;
}

std::vector<std::string> collect_point_files(const std::vector<std::string>& inputs) {
  return collect_files(inputs, io::is_point_cloud_file, "point-cloud or mesh files (.ply .xyz .txt .pts .obj .off .stl)");
}

}  // namespace geograd::models::points
