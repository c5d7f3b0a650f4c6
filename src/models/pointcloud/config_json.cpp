#include "geograd/models/pointcloud/config_json.h"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "geograd/core/error.h"

namespace geograd::models::pointcloud {

const std::vector<std::string>& point_architectures() {
  static const std::vector<std::string> names = {"dgcnn", "pointnet", "pointnet2_ssg", "pointnet2_msg"};
  return names;
}

bool is_point_architecture(const std::string& a) {
  const std::vector<std::string>& names = point_architectures();
  return std::find(names.begin(), names.end(), a) != names.end();
}

const char* task_code(Task task) { return task == Task::Segmentation ? "seg" : "cls"; }

Task parse_task_code(const std::string& code) {
  GEOGRAD_CHECK(code == "cls" || code == "seg", "point model task must be 'cls' or 'seg', got '", code, "'");
  return code == "seg" ? Task::Segmentation : Task::Classification;
}

std::string architecture_family(const std::string& a) {
  GEOGRAD_CHECK(is_point_architecture(a), "unknown point architecture '", a,
                "' (known: dgcnn, pointnet, pointnet2_ssg, pointnet2_msg)");
  return a.rfind("pointnet2", 0) == 0 ? "pointnet2" : a;
}

std::string to_json(const PointModelConfig& c) {
  const nlohmann::json j = {{"architecture", c.architecture},
                            {"task", task_code(c.task)},
                            {"num_classes", c.num_classes},
                            {"num_points", c.num_points},
                            {"input_features", c.input_features},
                            {"num_categories", c.num_categories},
                            {"k", c.k},
                            {"emb_dims", c.emb_dims},
                            {"dropout", c.dropout},
                            {"feature_transform", c.feature_transform},
                            {"regularizer_weight", c.regularizer_weight}};
  return j.dump();
}

PointModelConfig config_from_json(const std::string& text) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const std::exception& e) {
    throw Error(std::string("point model config is not valid JSON: ") + e.what());
  }
  GEOGRAD_CHECK(j.is_object(), "point model config is not a JSON object");
  PointModelConfig c;
  // Every field is required: a config that silently took a default would build
  // another network than the one whose weights the file holds.
  auto get = [&](const char* key, auto& out) {
    GEOGRAD_CHECK(j.contains(key), "point model config lacks the field '", key, "'");
    try {
      j.at(key).get_to(out);
    } catch (const nlohmann::json::exception&) {
      throw Error(std::string("point model config: the field '") + key + "' has the wrong type");
    }
  };
  get("architecture", c.architecture);
  std::string task;
  get("task", task);
  c.task = parse_task_code(task);
  get("num_classes", c.num_classes);
  get("num_points", c.num_points);
  get("input_features", c.input_features);
  get("num_categories", c.num_categories);
  get("k", c.k);
  get("emb_dims", c.emb_dims);
  get("dropout", c.dropout);
  get("feature_transform", c.feature_transform);
  get("regularizer_weight", c.regularizer_weight);
  architecture_family(c.architecture);  // throws for an unknown name
  // Bounds far beyond any real model; a checkpoint is untrusted input, and these
  // sizes drive what sampling and inference allocate.
  auto bounded = [](const char* what, double v, double lo, double hi) {
    GEOGRAD_CHECK(v >= lo && v <= hi, "point model config: ", what, " must lie in [", lo, ", ", hi, "], got ", v);
  };
  bounded("num_classes", c.num_classes, 2, 100000);
  bounded("num_points", c.num_points, 1, 1 << 20);
  bounded("k", c.k, 1, std::min(c.num_points, 1024));
  bounded("input_features", c.input_features, 0, 3);
  bounded("num_categories", c.num_categories, 0, 100000);
  bounded("emb_dims", c.emb_dims, 1, 1 << 16);
  bounded("dropout", c.dropout, 0, 0.99);
  bounded("regularizer_weight", c.regularizer_weight, 0, 1e6);
  return c;
}

}  // namespace geograd::models::pointcloud
