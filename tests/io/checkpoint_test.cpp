// Checkpoints: a Module's parameters and buffers plus metadata survive a save/load
// cycle exactly; mismatched models and malformed metadata fail naming the file.
#include "geograd/io/checkpoint.h"

#include <gtest/gtest.h>

#include <cstring>

#include "geograd/core/build_info.h"
#include "geograd/core/random.h"
#include "geograd/io/safetensors.h"
#include "geograd/nn/checkpoint.h"
#include "geograd/nn/container.h"
#include "geograd/nn/linear.h"
#include "io/io_test_util.h"

using namespace geograd;
using namespace geograd::io;
using geograd::testing::expect_io_error;
using geograd::testing::ScratchDir;

namespace {

// Two layers, a float buffer and an integer buffer, nested one level.
struct TinyNet : nn::Module {
  explicit TinyNet(int64_t hidden, bool with_stats = true) {
    body = register_module("body", std::make_shared<nn::Sequential>());
    body->emplace_back<nn::Linear>(3, hidden);
    head = register_module("head", std::make_shared<nn::Linear>(hidden, 2, false));
    if (with_stats) {
      running_mean = register_buffer("running_mean", Tensor::uniform({hidden}, -1, 1));
      steps = register_buffer("num_batches_tracked", Tensor::full({}, 7, DType::I64));
    }
  }
  std::shared_ptr<nn::Sequential> body;
  std::shared_ptr<nn::Linear> head;
  Tensor running_mean, steps;
};

CheckpointInfo sample_info() {
  CheckpointInfo info;
  info.architecture = "tiny_net";
  info.config_json = R"({"hidden": 4, "activation": "relu"})";
  info.class_names = {"chair", "table", "caf\xC3\xA9"};
  info.normalization = {{"mean", {0.1, 1.0 / 3.0, -1e-300}}, {"std", {2.5}}};
  info.seed = UINT64_MAX;
  info.extra = {{"dataset", "shrec16"}};
  return info;
}

bool same_bits(const Tensor& a, const Tensor& b) {
  return a.dtype() == b.dtype() && a.shape() == b.shape() &&
         std::memcmp(a.raw_data(), b.raw_data(), a.nbytes()) == 0;
}

class Checkpoint : public ::testing::Test {
 protected:
  ScratchDir dir;
  std::string path = dir.file("model.safetensors");
};

}  // namespace

TEST_F(Checkpoint, RoundTripRestoresEveryTensorAndTheMetadata) {
  manual_seed(1);
  TinyNet saved(4);
  save_checkpoint(path, saved, sample_info());
  manual_seed(2);
  TinyNet loaded(4);
  loaded.steps.fill(0);
  ASSERT_FALSE(same_bits(saved.head->weight, loaded.head->weight));

  const CheckpointInfo info = load_checkpoint(path, loaded);
  for (const auto& [name, t] : saved.state()) EXPECT_TRUE(same_bits(t, loaded.state().at(name))) << name;
  const CheckpointInfo want = sample_info();
  EXPECT_EQ(info.architecture, want.architecture);
  EXPECT_EQ(info.config_json, want.config_json);
  EXPECT_EQ(info.class_names, want.class_names);
  EXPECT_EQ(info.normalization, want.normalization);  // doubles survive the JSON text exactly
  EXPECT_EQ(info.seed, want.seed);
  EXPECT_EQ(info.extra, want.extra);
  EXPECT_EQ(info.geograd_version, geograd_version());
}

TEST_F(Checkpoint, StoresStateDictNamesAsPlainSafetensors) {
  TinyNet net(4);
  save_checkpoint(path, net, sample_info());
  const TensorFile file = read_safetensors(path);
  std::vector<std::string> names;
  for (const auto& [name, t] : file.tensors) names.push_back(name);
  EXPECT_EQ(names, (std::vector<std::string>{"body.0.bias", "body.0.weight", "head.weight", "num_batches_tracked",
                                             "running_mean"}));
  EXPECT_EQ(file.metadata.at("class_names"), R"(["chair","table","caf)" "\xC3\xA9" R"("])");
  EXPECT_EQ(file.metadata.at("seed"), "18446744073709551615");
  EXPECT_EQ(file.tensors.at("num_batches_tracked").dtype(), DType::I64);
}

TEST_F(Checkpoint, ShapeMismatchNamesTheFileAndTheTensorAndChangesNothing) {
  TinyNet small(4);
  save_checkpoint(path, small, sample_info());
  TinyNet big(8);
  const Tensor before = big.head->weight.clone();
  expect_io_error([&] { load_checkpoint(path, big); },
                  {path, "shape mismatch for body.0.bias: file (4), model (8)"});
  EXPECT_TRUE(same_bits(before, big.head->weight));
}

TEST_F(Checkpoint, MissingAndUnexpectedTensorsAreNamed) {
  TinyNet bare(4, /*with_stats=*/false);
  save_checkpoint(path, bare, sample_info());
  TinyNet full(4);
  expect_io_error([&] { load_checkpoint(path, full); }, {path, "missing tensors: num_batches_tracked, running_mean"});
  save_checkpoint(path, full, sample_info());
  expect_io_error([&] { load_checkpoint(path, bare); }, {path, "unexpected tensors: num_batches_tracked, running_mean"});
}

TEST_F(Checkpoint, ReadsMetadataWithoutTensorsAndPlainFilesWithDefaults) {
  TinyNet net(4);
  save_checkpoint(path, net, sample_info());
  EXPECT_EQ(read_checkpoint_info(path).class_names, sample_info().class_names);

  TensorFile plain;
  plain.tensors = net.state();
  write_safetensors(path, plain);
  const CheckpointInfo info = load_checkpoint(path, net);
  EXPECT_EQ(info.architecture, "");
  EXPECT_EQ(info.config_json, "{}");
  EXPECT_TRUE(info.class_names.empty() && info.normalization.empty() && info.extra.empty());
}

TEST_F(Checkpoint, RefusesToSaveBadMetadata) {
  TinyNet net(4);
  CheckpointInfo info = sample_info();
  info.config_json = "[1, 2]";
  expect_io_error([&] { save_checkpoint(path, net, info); }, {path, "config must be a JSON object"});
  info.config_json = "{\"k\": ";
  expect_io_error([&] { save_checkpoint(path, net, info); }, {path, "'config' is not valid JSON"});
  info = sample_info();
  info.normalization["std"] = {1.0, NAN};
  expect_io_error([&] { save_checkpoint(path, net, info); }, {path, "normalization statistic 'std'"});
  info = sample_info();
  info.extra["seed"] = "3";
  expect_io_error([&] { save_checkpoint(path, net, info); }, {path, "'seed' is reserved"});
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST_F(Checkpoint, RefusesMalformedMetadataInAFile) {
  TinyNet net(4);
  auto write_with = [&](const std::string& key, const std::string& value) {
    TensorFile f;
    f.tensors = net.state();
    f.metadata[key] = value;
    write_safetensors(path, f);
  };
  const std::pair<std::string, std::string> cases[][2] = {
      {{"class_names", "[\"a\", 3]"}, {"class_names", "array of strings"}},
      {{"class_names", "not json"}, {"class_names", "not valid JSON"}},
      {{"normalization", "{\"mean\": [\"x\"]}"}, {"'mean'", "array of numbers"}},
      {{"normalization", "[]"}, {"normalization", "JSON object"}},
      {{"seed", "12a"}, {"seed", "non-negative integer"}},
      {{"seed", "-1"}, {"seed", "non-negative integer"}},
      {{"seed", "99999999999999999999"}, {"seed", "does not fit in 64 bits"}},
      {{"config", "3"}, {"config", "JSON object"}},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c[0].first + " = " + c[0].second);
    write_with(c[0].first, c[0].second);
    expect_io_error([&] { load_checkpoint(path, net); }, {path, c[1].first, c[1].second});
    expect_io_error([&] { read_checkpoint_info(path); }, {path, c[1].first, c[1].second});
  }
}
