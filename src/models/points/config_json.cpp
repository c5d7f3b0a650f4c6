#include "geograd/models/points/config_json.h"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "geograd/core/error.h"

namespace geograd::models::points {

const std::vector<std::string>& point_architectures() {
  static const std::vector<std::string> names = {"dgcnn", "pointnet", "pointnet2_ssg", "pointnet2_msg"};
  return names;
}

bool is_point_architecture(const std::string& a) {
  const std::vector<std::string>& names = point_architectures();
  return std::find(names.begin(), names.end(), a) != names.end();
}

std::string architecture_family(const std::string& a) {
  GEOGRAD_CHECK(is_point_architecture(a), "unknown point architecture '", a,
                "' (known: dgcnn, pointnet, pointnet2_ssg, pointnet2_msg)");
  return a.rfind("pointnet2", 0) == 0 ? "pointnet2" : a;
}

std::string to_json(const PointModelConfig& c) {
  const nlohmann::json j = {{"architecture", c.architecture},
                            {"task", c.task},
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
  get("task", c.task);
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
  GEOGRAD_CHECK(c.task == "cls" || c.task == "seg", "point model config: task must be 'cls' or 'seg', got '", c.task,
                "'");
  GEOGRAD_CHECK(c.num_classes >= 2, "point model config: num_classes must be at least 2, got ", c.num_classes);
  GEOGRAD_CHECK(c.num_points >= 1 && c.k >= 1, "point model config: num_points and k must be positive");
  return c;
}

}  // namespace geograd::models::points
