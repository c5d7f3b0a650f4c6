#include "geograd/models/pointcloud/inference.h"

#include <filesystem>

#include "geograd/core/error.h"
#include "geograd/io/point_io.h"
#include "geograd/models/dataset.h"
#include "geograd/models/pointcloud/data.h"
#include "geograd/models/pointcloud/evaluate.h"

namespace geograd::models::pointcloud {

namespace fs = std::filesystem;

CloudOptions cloud_options(const PointModel& model) {
  CloudOptions o;
  o.num_points = model.config.num_points;
  o.k = model.config.k;
  o.seed = model.info.seed;
  o.need_normals = model.config.input_features == 3;
  return o;
}

std::vector<CloudClassification> classify_files(PointModel& model, const std::vector<std::string>& paths,
                                                int batch_size, bool keep_going) {
  const PointModelConfig& c = model.config;
  GEOGRAD_CHECK(c.task == Task::Classification, "this model segments point clouds; use `geograd segment`");
  const CloudOptions o = cloud_options(model);
  return classify_loaded<PointExample>(
      paths, [&](const std::string& path) { return load_cloud(path, o); },
      [&](const std::vector<const PointExample*>& clouds) { return predict(*model.net, clouds, c, batch_size); },
      keep_going);
}

CloudSegmentation segment_file(PointModel& model, const std::string& path) {
  const PointModelConfig& c = model.config;
  GEOGRAD_CHECK(c.task == Task::Segmentation, "this model classifies point clouds; use `geograd classify`");
  CloudOptions o = cloud_options(model);
  o.keep_original = true;
  io::PointCloud input = io::read_point_cloud(path);
  const PointExample ex = load_cloud(input, path, o);
  const Tensor probs = predict(*model.net, {&ex}, c, 1);
  CloudSegmentation s;
  s.path = path;
  s.warnings = ex.warnings;
  s.probabilities = probs.to_vector<float>();
  s.labels = argmax_rows(probs);
  s.points.assign(ex.original_xyz.begin(), ex.original_xyz.end());
  if (input.is_mesh()) {
    s.vertices = std::move(input.mesh.vertices);
    s.faces = std::move(input.mesh.faces);
    s.face_labels = nearest_labels(face_centroids(s.vertices, s.faces), s.points, s.labels.data());
  } else {
    const float* p = input.xyz.data<float>();
    s.input_points.assign(p, p + input.xyz.numel());
    s.input_labels = nearest_labels(s.input_points, s.points, s.labels.data());
  }
  return s;
}

std::vector<std::string> collect_point_files(const std::vector<std::string>& inputs) {
  return collect_files(inputs, io::is_point_cloud_file, "point-cloud or mesh files (.ply .pcd .xyz .txt .pts .obj .off .stl)");
}

}  // namespace geograd::models::pointcloud
