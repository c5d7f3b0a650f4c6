#include "geograd/models/meshgraph/config.h"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "geograd/core/error.h"

namespace geograd::models::meshgraph {

const std::vector<std::string>& meshgraph_architectures() {
  static const std::vector<std::string> names = {"meshgraph_gcn", "meshgraph_gat"};
  return names;
}

bool uses_attention(const MeshGraphConfig& c) { return c.architecture == "meshgraph_gat"; }

std::string to_json(const MeshGraphConfig& c) {
  const nlohmann::json j = {{"architecture", c.architecture}, {"num_classes", c.num_classes},
                            {"input_features", c.input_features}, {"width", c.width},
                            {"blocks", c.blocks}, {"heads", c.heads}, {"dropout", c.dropout}};
  return j.dump();
}

MeshGraphConfig config_from_json(const std::string& text) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const std::exception& e) {
    throw Error(std::string("mesh graph model config is not valid JSON: ") + e.what());
  }
  GEOGRAD_CHECK(j.is_object(), "mesh graph model config is not a JSON object");
  MeshGraphConfig c;
  auto get = [&](const char* key, auto& out) {
    GEOGRAD_CHECK(j.contains(key), "mesh graph model config lacks the field '", key, "'");
    try {
      j.at(key).get_to(out);
    } catch (const nlohmann::json::exception&) {
      throw Error(std::string("mesh graph model config: the field '") + key + "' has the wrong type");
    }
  };
  get("architecture", c.architecture);
  get("num_classes", c.num_classes);
  get("input_features", c.input_features);
  get("width", c.width);
  get("blocks", c.blocks);
  get("heads", c.heads);
  get("dropout", c.dropout);
  const std::vector<std::string>& names = meshgraph_architectures();
  GEOGRAD_CHECK(std::find(names.begin(), names.end(), c.architecture) != names.end(),
                "mesh graph model config: unknown architecture '", c.architecture,
                "' (known: meshgraph_gcn, meshgraph_gat)");
  // A checkpoint is untrusted input and these sizes drive what building the network allocates.
  auto bounded = [](const char* what, double v, double lo, double hi) {
    GEOGRAD_CHECK(v >= lo && v <= hi, "mesh graph model config: ", what, " must lie in [", lo, ", ", hi, "], got ", v);
  };
  bounded("num_classes", c.num_classes, 2, 100000);
  bounded("input_features", c.input_features, 6, 6);
  bounded("width", c.width, 1, 1 << 14);
  bounded("blocks", c.blocks, 1, 256);
  bounded("heads", c.heads, 1, 64);
  bounded("dropout", c.dropout, 0, 0.99);
  GEOGRAD_CHECK(!uses_attention(c) || c.width % c.heads == 0, "mesh graph model config: width ", c.width,
                " is not a multiple of heads ", c.heads);
  return c;
}

const std::vector<MeshGraphPreset>& meshgraph_presets() {
  static const std::vector<MeshGraphPreset> presets = [] {
    MeshGraphPreset gcn;
    gcn.name = "gcn-seg";
    gcn.summary =
        "GCN vertex segmenter (Kipf GCNConv, residual blocks as DeepGCNs' ResGCN) on the mesh vertex graph, xyz + "
        "normals, SO(3) rotations; per-face labels from its vertices (human_seg, MeshCNN layout)";
    gcn.config.architecture = "meshgraph_gcn";
    MeshGraphPreset gat = gcn;
    gat.name = "gat-seg";
    gat.summary = "The same network with GATConv blocks (4 heads concatenated) in place of GCNConv";
    gat.config.architecture = "meshgraph_gat";
    return std::vector<MeshGraphPreset>{gcn, gat};
  }();
  return presets;
}

const MeshGraphPreset& find_meshgraph_preset(const std::string& name) {
  std::string known;
  for (const MeshGraphPreset& p : meshgraph_presets()) {
    if (p.name == name) return p;
    known += (known.empty() ? "" : ", ") + p.name;
  }
  throw Error("unknown mesh graph preset '" + name + "' (known: " + known + ")");
}

}  // namespace geograd::models::meshgraph
