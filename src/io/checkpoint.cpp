#include "geograd/io/checkpoint.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "geograd/core/build_info.h"
#include "geograd/io/safetensors.h"

#define CHECKPOINT_CHECK(cond, path, ...) GEOGRAD_CHECK_AS(::geograd::IoError, cond, path, ": ", __VA_ARGS__)

namespace geograd::io {
namespace {

using json = nlohmann::json;

const char* const kArchitecture = "architecture";
const char* const kConfig = "config";
const char* const kClassNames = "class_names";
const char* const kNormalization = "normalization";
const char* const kSeed = "seed";
const char* const kVersion = "geograd_version";

bool is_reserved(const std::string& key) {
  for (const char* k : {kArchitecture, kConfig, kClassNames, kNormalization, kSeed, kVersion})
    if (key == k) return true;
  return false;
}

json parse_json(const std::string& text, const std::string& key, const std::string& path) {
  try {
    return json::parse(text);
  } catch (const json::exception&) {
    throw IoError(path + ": metadata '" + key + "' is not valid JSON: " + text.substr(0, 80));
  }
}

std::string dump(const json& j, const std::string& key, const std::string& path) {
  try {
    return j.dump();
  } catch (const json::exception& e) {
    throw IoError(path + ": metadata '" + key + "' cannot be written (" + e.what() + ")");
  }
}

std::map<std::string, std::string> encode(const CheckpointInfo& info, const std::string& path) {
  CHECKPOINT_CHECK(parse_json(info.config_json, kConfig, path).is_object(), path,
                   "the model config must be a JSON object, got: ", info.config_json.substr(0, 80));
  json norm = json::object();
  for (const auto& [name, values] : info.normalization) {
    for (double v : values)
      CHECKPOINT_CHECK(std::isfinite(v), path, "normalization statistic '", name, "' holds ", v);
    norm[name] = values;
  }
  std::map<std::string, std::string> meta = info.extra;
  for (const auto& [key, value] : meta)
    CHECKPOINT_CHECK(!is_reserved(key), path, "extra metadata key '", key, "' is reserved for the checkpoint itself");
  meta[kArchitecture] = info.architecture;
  meta[kConfig] = info.config_json;
  meta[kClassNames] = dump(json(info.class_names), kClassNames, path);
  meta[kNormalization] = dump(norm, kNormalization, path);
  meta[kSeed] = std::to_string(info.seed);
  meta[kVersion] = geograd_version();
  return meta;
}

std::vector<std::string> decode_class_names(const std::string& text, const std::string& path) {
  const json j = parse_json(text, kClassNames, path);
  bool ok = j.is_array();
  for (const json& e : j) ok = ok && e.is_string();
  CHECKPOINT_CHECK(ok, path, "metadata 'class_names' must be a JSON array of strings");
  return j.get<std::vector<std::string>>();
}

std::map<std::string, std::vector<double>> decode_normalization(const std::string& text, const std::string& path) {
  const json j = parse_json(text, kNormalization, path);
  CHECKPOINT_CHECK(j.is_object(), path, "metadata 'normalization' must be a JSON object of number arrays");
  std::map<std::string, std::vector<double>> out;
  for (const auto& [name, values] : j.items()) {
    bool ok = values.is_array();
    for (const json& v : values) ok = ok && v.is_number();
    CHECKPOINT_CHECK(ok, path, "normalization statistic '", name, "' must be an array of numbers");
    out[name] = values.get<std::vector<double>>();
  }
  return out;
}

uint64_t decode_seed(const std::string& text, const std::string& path) {
  const bool digits = !text.empty() && text.size() <= 20 && text.find_first_not_of("0123456789") == std::string::npos;
  CHECKPOINT_CHECK(digits, path, "metadata 'seed' must be a non-negative integer, got '", text, "'");
  errno = 0;
  const unsigned long long v = std::strtoull(text.c_str(), nullptr, 10);
  CHECKPOINT_CHECK(errno != ERANGE, path, "metadata 'seed' ", text, " does not fit in 64 bits");
  return v;
}

CheckpointInfo decode(std::map<std::string, std::string> meta, const std::string& path) {
  CheckpointInfo info;
  auto take = [&meta](const char* key, std::string* out) {
    auto it = meta.find(key);
    if (it == meta.end()) return false;
    *out = std::move(it->second);
    meta.erase(it);
    return true;
  };
  std::string text;
  take(kArchitecture, &info.architecture);
  if (take(kConfig, &info.config_json))
    CHECKPOINT_CHECK(parse_json(info.config_json, kConfig, path).is_object(), path,
                     "metadata 'config' must be a JSON object");
  if (take(kClassNames, &text)) info.class_names = decode_class_names(text, path);
  if (take(kNormalization, &text)) info.normalization = decode_normalization(text, path);
  if (take(kSeed, &text)) info.seed = decode_seed(text, path);
  take(kVersion, &info.geograd_version);
  info.extra = std::move(meta);
  return info;
}

}  // namespace

constexpr const char* kOptimizerPrefix = "optimizer.";

void save_checkpoint(const std::string& path, const std::map<std::string, Tensor>& state,
                     const CheckpointInfo& info, const std::map<std::string, Tensor>& optimizer_state) {
  TensorFile file;
  file.tensors = state;
  for (const auto& [name, t] : file.tensors)
    CHECKPOINT_CHECK(name.rfind(kOptimizerPrefix, 0) != 0, path, "model tensor '", name,
                     "' uses the prefix reserved for optimiser state");
  for (const auto& [name, t] : optimizer_state) file.tensors[kOptimizerPrefix + name] = t;
  file.metadata = encode(info, path);
  write_safetensors(path, file);
}

CheckpointInfo load_checkpoint(const std::string& path, std::map<std::string, Tensor>& state,
                               std::map<std::string, Tensor>* optimizer_state) {
  TensorFile file = read_safetensors(path);
  CheckpointInfo info = decode(std::move(file.metadata), path);
  const std::string prefix = kOptimizerPrefix;
  for (auto it = file.tensors.begin(); it != file.tensors.end();) {
    if (it->first.compare(0, prefix.size(), prefix) != 0) {
      ++it;
      continue;
    }
    if (optimizer_state) (*optimizer_state)[it->first.substr(prefix.size())] = it->second;
    it = file.tensors.erase(it);
  }
  state = std::move(file.tensors);
  return info;
}

CheckpointInfo read_checkpoint_info(const std::string& path) {
  return decode(read_safetensors_header(path).metadata, path);
}

}  // namespace geograd::io
