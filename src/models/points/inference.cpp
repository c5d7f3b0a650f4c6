#include "geograd/models/points/inference.h"

#include <filesystem>

#include "geograd/core/error.h"
#include "geograd/io/point_io.h"
#include "geograd/models/points/data.h"
#include "geograd/models/points/evaluate.h"
#include "geograd/points/knn.h"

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

// labels[nearest of points to each query]; both x, y, z rows in the same frame.
std::vector<int32_t> nearest_labels(const std::vector<double>& queries, const std::vector<double>& points,
                                    const std::vector<int32_t>& labels) {
  auto to_tensor = [](const std::vector<double>& v) {
    std::vector<float> f(v.begin(), v.end());
    return Tensor::from_vector(f, Shape{1, static_cast<int64_t>(v.size() / 3), 3});
  };
  const std::vector<int32_t> nearest =
      ::geograd::points::knn_search(to_tensor(queries), to_tensor(points), 1).index.to_vector<int32_t>();
  std::vector<int32_t> out(nearest.size());
  for (size_t i = 0; i < nearest.size(); ++i) out[i] = labels[static_cast<size_t>(nearest[i])];
  return out;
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
  std::vector<CloudClassification> out = classifications(paths, predict(*model.net, ptrs, c, batch_size));
  for (size_t i = 0; i < out.size(); ++i) out[i].warnings = clouds[i].warnings;
  return out;
}

CloudSegmentation segment_file(PointModel& model, const std::string& path) {
  const PointModelConfig& c = model.config;
  GEOGRAD_CHECK(c.task == "seg", "this model classifies point clouds; use `geograd classify`");
  CloudOptions o = options_of(model);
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
    std::vector<double> centroids(s.faces.size());
    for (size_t f = 0; f < s.faces.size(); f += 3)
      for (size_t c = 0; c < 3; ++c)
        centroids[f + c] = (s.vertices[3 * s.faces[f] + c] + s.vertices[3 * s.faces[f + 1] + c] +
                            s.vertices[3 * s.faces[f + 2] + c]) / 3;
    s.face_labels = nearest_labels(centroids, s.points, s.labels);
  } else {
    const float* p = input.xyz.data<float>();
    s.input_points.assign(p, p + input.xyz.numel());
    s.input_labels = nearest_labels(s.input_points, s.points, s.labels);
  }
  return s;
}

std::vector<std::string> collect_point_files(const std::vector<std::string>& inputs) {
  return collect_files(inputs, io::is_point_cloud_file, "point-cloud or mesh files (.ply .xyz .txt .pts .obj .off .stl)");
}

}  // namespace geograd::models::points
