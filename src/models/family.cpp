#include "geograd/models/family.h"

#include <algorithm>

#include "geograd/core/error.h"
#include "geograd/io/atomic_file.h"
#include "geograd/io/checkpoint.h"

namespace geograd::models {

const std::vector<const Family*>& families() {
  static const std::vector<const Family*> all = {
#define GEOGRAD_FAMILY(ns) &ns::family(),
#include "geograd/models/families.def"
#undef GEOGRAD_FAMILY
  };
  return all;
}

const Family& family_of_preset(const std::string& preset) {
  std::string known;
  for (const Family* f : families())
    for (const PresetInfo& p : f->presets) {
      if (p.name == preset) return *f;
      known += (known.empty() ? "" : ", ") + p.name;
    }
  throw Error("unknown preset '" + preset + "' (known: " + known + ")");
}

train::TrainSummary train_model(const TrainRequest& request) {
  const Family& family = family_of_preset(request.preset);
  check_options(request, family.train_options, family.title);
  if (!request.out_path.empty()) io::check_writable(request.out_path);  // before hours of training, not after
  return family.train(request);
}

std::unique_ptr<Model> load_model(const std::string& checkpoint) {
  const std::string architecture = io::read_checkpoint_info(checkpoint).architecture;
  for (const Family* f : families()) {
    const std::vector<std::string>& names = f->architectures;
    if (std::find(names.begin(), names.end(), architecture) != names.end()) return f->load(checkpoint);
  }
  throw IoError(checkpoint + ": architecture '" + architecture + "' is not a model geograd can run");
}

}  // namespace geograd::models
