#include "geograd/models/meshcnn/config.h"

#include <nlohmann/json.hpp>

#include "geograd/core/error.h"
#include "geograd/models/find_named.h"

namespace geograd::models::meshcnn {

namespace {
// The reference's --niter_decay default (500 since its commit ec36e7c, 2000
// before), which every train.sh but SHREC's leaves in place.
constexpr int kReferenceNiterDecay = 500;

Preset classification(std::string name, std::string dataset, std::vector<int64_t> pool_res, int niter_decay) {
  Preset p;
  p.name = std::move(name);
  p.dataset = std::move(dataset);
  p.summary = "MeshCNN classifier (mconvnet), reference scripts/" + p.dataset + "/train.sh";
  p.net.task = Task::Classification;
  p.net.ninput_edges = 750;
  p.net.ncf = {64, 128, 256, 256};
  p.net.pool_res = std::move(pool_res);
  p.net.resblocks = 1;
  p.net.norm = NormKind::Group;
  p.recipe.batch_size = 16;
  p.recipe.lr = 2e-4;
  p.recipe.niter = 100;
  p.recipe.niter_decay = niter_decay;
  p.recipe.augment.flip_edges = 0.2;
  p.recipe.augment.slide_verts = 0.2;
  return p;
}

Preset segmentation(std::string name, std::string dataset, int64_t ninput, std::vector<int64_t> pool_res,
                    double slide) {
  Preset p;
  p.name = std::move(name);
  p.dataset = std::move(dataset);
  p.summary = "MeshCNN segmentation U-Net (meshunet), reference settings for " + p.dataset;
  p.net.task = Task::Segmentation;
  p.net.ninput_edges = ninput;
  p.net.ncf = {32, 64, 128, 256};
  p.net.pool_res = std::move(pool_res);
  p.net.resblocks = 3;
  p.net.norm = NormKind::Instance;
  p.recipe.batch_size = 12;
  p.recipe.lr = 1e-3;
  p.recipe.niter = 100;
  p.recipe.niter_decay = kReferenceNiterDecay;
  p.recipe.augment.slide_verts = slide;
  return p;
}
}  // namespace

const std::vector<Preset>& presets() {
  static const std::vector<Preset> all = {
      classification("shrec_16", "shrec_16", {600, 450, 300, 180}, 100),
      classification("cubes", "cubes", {600, 450, 300, 210}, kReferenceNiterDecay),
      segmentation("human_seg", "human_seg", 2280, {1800, 1350, 600}, 0.2),
      segmentation("coseg_aliens", "coseg_aliens", 2280, {1800, 1350, 600}, 0.2),
      segmentation("coseg_vases", "coseg_vases", 1500, {1050, 600, 300}, 0.0),
      segmentation("coseg_chairs", "coseg_chairs", 1500, {1050, 600, 300}, 0.0),
  };
  return all;
}

const Preset& find_preset(const std::string& name) { return find_named(presets(), name, "preset"); }

namespace {
const char* norm_name(NormKind n) {
  switch (n) {
    case NormKind::Group: return "group";
    case NormKind::Batch: return "batch";
    case NormKind::Instance: return "instance";
    case NormKind::None: break;
  }
  return "none";
}
const char* pool_mode_name(mesh::PoolMode m) { return m == mesh::PoolMode::parity ? "parity" : "exact"; }
}  // namespace

std::string to_json(const NetConfig& c) {
  nlohmann::json j = {{"task", task_name(c.task)},
                      {"ninput_edges", c.ninput_edges},
                      {"ncf", c.ncf},
                      {"pool_res", c.pool_res},
                      {"resblocks", c.resblocks},
                      {"norm", norm_name(c.norm)},
                      {"num_groups", c.num_groups},
                      {"fc_n", c.fc_n},
                      {"nclasses", c.nclasses},
                      {"feature_mode", mesh::feature_mode_name(c.feature_mode)},
                      {"pool_mode", pool_mode_name(c.pool_mode)}};
  return j.dump();
}

NetConfig net_config_from_json(const std::string& text) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const std::exception& e) {
    throw Error(std::string("MeshCNN config is not valid JSON: ") + e.what());
  }
  NetConfig c;
  auto field = [&](const char* key) -> const nlohmann::json& {
    GEOGRAD_CHECK(j.contains(key), "MeshCNN config lacks the field '", key, "'");
    return j.at(key);
  };
  try {
    const std::string task = field("task").get<std::string>();
    GEOGRAD_CHECK(task == "classification" || task == "segmentation", "MeshCNN config: unknown task '", task, "'");
    c.task = task == "classification" ? Task::Classification : Task::Segmentation;
    c.ninput_edges = field("ninput_edges").get<int64_t>();
    c.ncf = field("ncf").get<std::vector<int64_t>>();
    c.pool_res = field("pool_res").get<std::vector<int64_t>>();
    c.resblocks = field("resblocks").get<int>();
    const std::string norm = field("norm").get<std::string>();
    bool known = false;
    for (NormKind k : {NormKind::Group, NormKind::Batch, NormKind::None, NormKind::Instance})
      if (norm == norm_name(k)) c.norm = k, known = true;
    GEOGRAD_CHECK(known, "MeshCNN config: unknown norm '", norm, "'");
    // U-Net checkpoints written before "instance" was recorded carry the
    // classifier's default "group", which they never used.
    if (c.task == Task::Segmentation && c.norm == NormKind::Group) c.norm = NormKind::Instance;
    GEOGRAD_CHECK((c.task == Task::Segmentation) == (c.norm == NormKind::Instance), "MeshCNN config: ",
                  c.task == Task::Segmentation ? "a U-Net's norm is instance" : "a classifier's norm is group, batch or none",
                  ", not '", norm, "'");
    c.num_groups = field("num_groups").get<int>();
    c.fc_n = field("fc_n").get<int64_t>();
    c.nclasses = field("nclasses").get<int64_t>();
    c.feature_mode = mesh::parse_feature_mode(field("feature_mode").get<std::string>());
    const std::string pool = field("pool_mode").get<std::string>();
    GEOGRAD_CHECK(pool == "parity" || pool == "exact", "MeshCNN config: unknown pool_mode '", pool, "'");
    c.pool_mode = pool == "parity" ? mesh::PoolMode::parity : mesh::PoolMode::exact;
  } catch (const nlohmann::json::exception& e) {
    throw Error(std::string("MeshCNN config has a field of the wrong type: ") + e.what());
  }
  // Bounds far beyond any real model; a checkpoint is untrusted input, and these
  // sizes drive what inference allocates (the weights are bounded by the file).
  auto bounded = [](const char* what, int64_t v, int64_t lo, int64_t hi) {
    GEOGRAD_CHECK(v >= lo && v <= hi, "MeshCNN config: ", what, " must lie in [", lo, ", ", hi, "], got ", v);
  };
  bounded("nclasses", c.nclasses, 2, 100000);
  bounded("ninput_edges", c.ninput_edges, 3, int64_t{1} << 24);
  bounded("the number of levels", static_cast<int64_t>(c.ncf.size()), 1, 16);
  for (int64_t ch : c.ncf) bounded("a channel width", ch, 1, 16384);
  for (int64_t r : c.pool_res) bounded("a pooling resolution", r, 1, c.ninput_edges);
  bounded("resblocks", c.resblocks, 0, 1000);
  bounded("num_groups", c.num_groups, 1, 16384);
  bounded("fc_n", c.fc_n, 1, 1 << 20);
  const size_t levels = c.task == Task::Classification ? c.ncf.size() : c.ncf.size() - 1;
  GEOGRAD_CHECK(!c.ncf.empty() && c.pool_res.size() == levels, "MeshCNN config: ", c.ncf.size(),
                " channel widths need ", levels, " pooling resolutions, got ", c.pool_res.size());
  return c;
}

}  // namespace geograd::models::meshcnn
