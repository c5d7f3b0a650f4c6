// Checkpoints are untrusted input: a configuration that would build a network
// larger than the file's weights, sizes past sane bounds, and weights or
// statistics that are not numbers are refused at load with a message naming
// the file, before the memory is taken.
#include <cmath>
#include <nlohmann/json.hpp>

#include "geograd/core/error.h"
#include "geograd/io/safetensors.h"
#include "geograd/models/family.h"
#include "geograd/models/pointcloud/config_json.h"
#include "geograd/models/pointcloud/presets.h"
#include "io/io_test_util.h"

using namespace geograd;
using geograd::testing::expect_io_error;
using geograd::testing::ScratchDir;

namespace {

const std::string kShrec = std::string(GEOGRAD_REPO_DATA) + "/models/shrec_16.safetensors";

// The shipped model with its metadata or tensors changed by `change`, written to `path`.
std::string altered(const std::string& path, const std::function<void(io::TensorFile&)>& change) {
  io::TensorFile f = io::read_safetensors(kShrec);
  change(f);
  io::write_safetensors(path, f);
  return path;
}

void set_config(io::TensorFile& f, const char* key, const nlohmann::json& value) {
  nlohmann::json config = nlohmann::json::parse(f.metadata.at("config"));
  config[key] = value;
  f.metadata["config"] = config.dump();
}

}  // namespace

TEST(HostileCheckpoint, AConfigurationLargerThanTheWeightsIsRefusedBeforeItsMemoryIsTaken) {
  ScratchDir dir;
  // 5 MB of weights asking for 1000 residual blocks per level (about 1.6 GB).
  const std::string file = altered(dir.file("deep.safetensors"), [](io::TensorFile& f) { set_config(f, "resblocks", 1000); });
  expect_io_error([&] { models::load_model(file); }, {"deep.safetensors", "larger than the weights the file holds"});
  const std::string wide = altered(dir.file("wide.safetensors"), [](io::TensorFile& f) {
    set_config(f, "ncf", std::vector<int64_t>{16384, 16384, 16384, 16384});
  });
  expect_io_error([&] { models::load_model(wide); }, {"wide.safetensors", "larger than the weights"});
}

TEST(HostileCheckpoint, SizesPastSaneBoundsAreRefused) {
  ScratchDir dir;
  const std::string file = altered(dir.file("huge.safetensors"), [](io::TensorFile& f) {
    set_config(f, "ninput_edges", int64_t{1} << 40);
  });
  expect_io_error([&] { models::load_model(file); }, {"huge.safetensors", "ninput_edges must lie in"});
}

TEST(HostileCheckpoint, WeightsOrStatisticsThatAreNotNumbersAreRefused) {
  ScratchDir dir;
  const std::string nan_weight = altered(dir.file("nan.safetensors"), [](io::TensorFile& f) {
    Tensor& t = f.tensors.begin()->second;
    t.data<float>()[0] = std::nanf("");
  });
  const std::string first = io::read_safetensors(kShrec).tensors.begin()->first;
  expect_io_error([&] { models::load_model(nan_weight); }, {"nan.safetensors", first, "NaN"});
  const std::string inf_std = altered(dir.file("std.safetensors"), [](io::TensorFile& f) {
    nlohmann::json n = nlohmann::json::parse(f.metadata.at("normalization"));
    n["std"][2] = 0.0;
    f.metadata["normalization"] = n.dump();
  });
  expect_io_error([&] { models::load_model(inf_std); }, {"std.safetensors", "positive std"});
}

TEST(HostileCheckpoint, PointModelSizesPastSaneBoundsAreRefused) {
  models::pointcloud::PointModelConfig c = models::pointcloud::find_point_preset("dgcnn-cls").config;
  c.num_classes = 40;
  nlohmann::json j = nlohmann::json::parse(models::pointcloud::to_json(c));
  EXPECT_NO_THROW(models::pointcloud::config_from_json(j.dump()));
  for (const auto& [key, value] : std::vector<std::pair<std::string, nlohmann::json>>{
           {"num_points", 100000000}, {"k", 5000}, {"emb_dims", 1 << 30}, {"num_classes", 1}, {"dropout", 1.5}}) {
    nlohmann::json bad = j;
    bad[key] = value;
    try {
      models::pointcloud::config_from_json(bad.dump());
      ADD_FAILURE() << key << " = " << value << " was accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(key + " must lie in"), std::string::npos) << e.what();
    }
  }
}
