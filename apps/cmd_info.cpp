// geograd info FILE [--json]: what a file holds.
//   .safetensors (checkpoints too): tensors (name, dtype, shape) and metadata,
//     read from the header only;
//   .obj .off .ply .stl: vertex, face, edge, boundary-edge, non-manifold-edge
//     and connected-component counts (io::inspect_mesh).
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <memory>
#include <ostream>

#include "cli.h"
#include "geograd/core/error.h"
#include "geograd/io/mesh_io.h"
#include "geograd/io/safetensors.h"

namespace geograd::cli {
namespace {

using json = nlohmann::ordered_json;

std::string pad(std::string s, size_t width) {
  if (s.size() < width) s.resize(width, ' ');
  return s;
}

void info_safetensors(const std::string& path, bool as_json) {
  const io::SafetensorsHeader h = io::read_safetensors_header(path);
  int64_t values = 0;
  uint64_t bytes = 0;
  for (const auto& [name, e] : h.tensors) {
    values += e.shape.numel();
    bytes += e.end - e.begin;
  }
  if (as_json) {
    json tensors = json::array();
    for (const auto& [name, e] : h.tensors)
      tensors.push_back({{"name", name}, {"dtype", io::safetensors_dtype_name(e.dtype)}, {"shape", e.shape.vec()}});
    print_json({{"file", path}, {"format", "safetensors"}, {"tensors", tensors}, {"metadata", h.metadata},
                {"num_values", values}, {"data_bytes", bytes}});
    return;
  }
  size_t name_w = 4, dtype_w = 5;
  for (const auto& [name, e] : h.tensors) name_w = std::max(name_w, name.size());
  std::ostream& o = out();
  o << path << ": safetensors, " << h.tensors.size() << " tensors, " << values << " values, " << bytes
    << " bytes of data\n";
  if (!h.tensors.empty()) o << "tensors:\n  " << pad("name", name_w) << "  " << pad("dtype", dtype_w) << "  shape\n";
  for (const auto& [name, e] : h.tensors)
    o << "  " << pad(name, name_w) << "  " << pad(io::safetensors_dtype_name(e.dtype), dtype_w) << "  "
      << e.shape.str() << "\n";
  if (!h.metadata.empty()) o << "metadata:\n";
  for (const auto& [key, value] : h.metadata) o << "  " << key << ": " << printable(value) << "\n";
}

void info_mesh(const std::string& path, bool as_json) {
  const io::MeshStats s = io::inspect_mesh(path);
  const std::vector<std::pair<const char*, int64_t>> counts = {
      {"vertices", s.vertices},
      {"faces", s.faces},
      {"edges", s.edges},
      {"boundary_edges", s.boundary_edges},
      {"non_manifold_edges", s.non_manifold_edges},
      {"components", s.components},
      {"isolated_vertices", s.isolated_vertices},
      {"degenerate_faces", s.degenerate_faces},
      {"polygon_faces", s.polygon_faces},
  };
  const std::vector<double> lo(s.bbox_min, s.bbox_min + 3), hi(s.bbox_max, s.bbox_max + 3);
  if (as_json) {
    json j = {{"file", path}, {"format", "mesh"}};
    for (const auto& [key, n] : counts) j[key] = n;
    j["closed_manifold"] = s.closed_manifold();
    j["bbox_min"] = lo;
    j["bbox_max"] = hi;
    print_json(j);
    return;
  }
  std::ostream& o = out();
  o << path << ": mesh\n";
  for (const auto& [key, n] : counts) {
    std::string label = key;
    std::replace(label.begin(), label.end(), '_', ' ');
    o << "  " << pad(label, 20) << n << "\n";
  }
  o << "  " << pad("closed manifold", 20) << (s.closed_manifold() ? "yes" : "no") << "\n";
  o << "  " << pad("bounding box", 20) << json(lo).dump() << " .. " << json(hi).dump() << "\n";
}

}  // namespace

Command add_info_command(CLI::App& app, const Globals& globals) {
  struct Options {
    std::string file;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("info", "Show what a checkpoint (.safetensors) or mesh file holds");
  sub->add_option("file", opt->file, "A .safetensors, .obj, .off, .ply or .stl file")->required();
  sub->add_flag("--json", opt->json, "Print the result as JSON");
  return {sub, [opt] {
            const std::string ext = io::lower_extension(opt->file);
            if (ext == ".safetensors") return info_safetensors(opt->file, opt->json);
            const bool mesh = ext == ".obj" || ext == ".off" || ext == ".ply" || ext == ".stl";
            GEOGRAD_CHECK_AS(IoError, mesh, opt->file, ": unknown file type '", ext,
                             "' (expected .safetensors, .obj, .off, .ply or .stl)");
            info_mesh(opt->file, opt->json);
          }};
}

}  // namespace geograd::cli
