#include "geograd/models/diffusionnet/config.h"

#include <nlohmann/json.hpp>
#include <utility>

#include "geograd/core/error.h"
#include "geograd/models/find_named.h"

namespace geograd::models::diffusionnet {

Input parse_input(const std::string& name) {
  GEOGRAD_CHECK(name == "xyz" || name == "hks", "unknown DiffusionNet input '", name, "' (xyz or hks)");
  return name == "xyz" ? Input::Xyz : Input::Hks;
}

const char* input_name(Input input) { return input == Input::Xyz ? "xyz" : "hks"; }

int64_t input_channels(const ModelConfig& c) { return c.input == Input::Xyz ? 3 : c.hks_times; }

std::string to_json(const ModelConfig& c) {
  const nlohmann::json j = {{"task", task_name(c.task)},
                            {"input", input_name(c.input)},
                            {"eigenpairs", c.eigenpairs},
                            {"hks_times", c.hks_times},
                            {"in_channels", c.net.in_channels},
                            {"out_channels", c.net.out_channels},
                            {"width", c.net.width},
                            {"blocks", c.net.blocks},
                            {"dropout", c.net.dropout},
                            {"gradient_rotations", c.net.gradient_rotations},
                            {"readout", readout_name(c.net.readout)}};
  return j.dump();
}

ModelConfig config_from_json(const std::string& text) {
  ModelConfig c;
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    const std::string task = j.at("task").get<std::string>();
    GEOGRAD_CHECK(task == "classification" || task == "segmentation", "unknown task '", task, "'");
    c.task = task == "segmentation" ? Task::Segmentation : Task::Classification;
    c.input = parse_input(j.at("input").get<std::string>());
    c.eigenpairs = j.at("eigenpairs").get<int>();
    c.hks_times = j.at("hks_times").get<int>();
    c.net.in_channels = j.at("in_channels").get<int64_t>();
    c.net.out_channels = j.at("out_channels").get<int64_t>();
    c.net.width = j.at("width").get<int64_t>();
    c.net.blocks = j.at("blocks").get<int>();
    c.net.dropout = j.at("dropout").get<bool>();
    c.net.gradient_rotations = j.at("gradient_rotations").get<bool>();
    c.net.readout = parse_readout(j.at("readout").get<std::string>());
  } catch (const nlohmann::json::exception& e) {
    throw Error(std::string("DiffusionNet config: ") + e.what());
  }
  GEOGRAD_CHECK(c.eigenpairs >= 1 && c.eigenpairs <= 4096 && c.hks_times >= 1 && c.hks_times <= 1024 &&
                    c.net.width >= 1 && c.net.width <= 4096 && c.net.blocks >= 1 && c.net.blocks <= 64 &&
                    c.net.out_channels >= 1 && c.net.in_channels == input_channels(c),
                "DiffusionNet config out of range: ", text);
  return c;
}

namespace {
Preset preset(std::string name, std::string summary, Task task, int64_t width, bool dropout, Readout readout,
              double label_smoothing) {
  Preset p;
  p.name = std::move(name), p.summary = std::move(summary);
  p.config.task = task;
  p.config.net.width = width, p.config.net.dropout = dropout, p.config.net.readout = readout;
  p.recipe.label_smoothing = label_smoothing;
  return p;
}
}  // namespace

const std::vector<Preset>& presets() {
  static const std::vector<Preset> all = {
      preset("diffusionnet_shrec_16",
             "DiffusionNet classification, classification_shrec11.py's recipe (width 64, global mean, label "
             "smoothing 0.2)",
             Task::Classification, 64, false, Readout::GlobalMean, 0.2),
      preset("diffusionnet_human_seg",
             "DiffusionNet per-face segmentation, human_segmentation_original.py's recipe (width 128, dropout, face "
             "read-out)",
             Task::Segmentation, 128, true, Readout::Faces, 0.0),
  };
  return all;
}

const Preset& find_preset(const std::string& name) { return find_named(presets(), name, "DiffusionNet preset"); }

}  // namespace geograd::models::diffusionnet
