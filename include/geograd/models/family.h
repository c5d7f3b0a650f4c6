#pragma once
// The seam between the commands and the model families. A family (one folder
// under models/) describes itself as a Family and is registered by one line in
// models/families.def; `geograd train` finds it by preset name, `classify`,
// `segment` and `eval` by the checkpoint's metadata, and none of them names it.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "geograd/models/model.h"
#include "geograd/models/task.h"
#include "geograd/models/train_request.h"
#include "geograd/train/trainer.h"

namespace geograd::models {

struct PresetInfo {
  std::string name;
  std::string summary;  // one line: what it trains, after which reference
  Task task = Task::Classification;
};

// What a family is, as data: the registry and the commands need nothing else.
struct Family {
  std::string name;   // "meshcnn"
  std::string title;  // for messages: "MeshCNN presets such as ..."
  std::vector<PresetInfo> presets;
  // The options `train` takes for this family beyond TrainRequest's own.
  std::vector<OptionSpec> train_options;
  // The checkpoint architectures (metadata "architecture") this family reads.
  std::vector<std::string> architectures;
  // request.options are checked against train_options before this is called.
  std::function<train::TrainSummary(const TrainRequest& request)> train;
  std::function<std::unique_ptr<Model>(const std::string& checkpoint)> load;
};

// A family's `load`: its Model type, constructed from the checkpoint's path.
template <class M>
std::unique_ptr<Model> load_as(const std::string& checkpoint) {
  return std::make_unique<M>(checkpoint);
}

// Every family's family(), declared from the registration list.
#define GEOGRAD_FAMILY(ns) \
  namespace ns {           \
  const Family& family();  \
  }
#include "geograd/models/families.def"
#undef GEOGRAD_FAMILY

// The registered families, in families.def order.
const std::vector<const Family*>& families();
// Throws geograd::Error listing every preset when no family has `preset`.
const Family& family_of_preset(const std::string& preset);
// Trains with the preset's family, its options checked first.
train::TrainSummary train_model(const TrainRequest& request);
// Loads any checkpoint by its metadata; throws geograd::IoError naming the file
// when no family reads its architecture.
std::unique_ptr<Model> load_model(const std::string& checkpoint);

}  // namespace geograd::models
