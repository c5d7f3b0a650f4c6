// geograd segment --model MODEL INPUT --out OUT.ply [--json]: the labels a
// segmentation model gives an input, written where a person can look at them:
//   a mesh         OUT.ply with its faces coloured by label; beside it OUT.eseg
//                  when the model labels edges (MeshCNN: one label per edge in
//                  MeshCNN's edge order, values as in the training data's .eseg
//                  files), OUT.points.ply when it labelled points of the surface
//                  (point models)
//   a point cloud  OUT.ply with every point coloured and carrying an int `label`
#include <filesystem>
#include <memory>
#include <ostream>

#include "cli.h"
#include "geograd/io/atomic_file.h"
#include "geograd/io/labels.h"
#include "geograd/io/mesh_write.h"
#include "geograd/models/family.h"

namespace geograd::cli {

namespace {

std::vector<int64_t> counts(const std::vector<int32_t>& labels, size_t classes) {
  std::vector<int64_t> c(classes, 0);
  for (int32_t l : labels) ++c[l];
  return c;
}

std::vector<std::string> names_of(const std::vector<int32_t>& labels, const std::vector<std::string>& names) {
  std::vector<std::string> out;
  for (int32_t l : labels) out.push_back(names[l]);
  return out;
}

// The files segment writes: OUT.ply, and beside it the side files the result has.
struct Outputs {
  std::string ply, eseg, points_ply;
};

Outputs output_names(const std::string& ply) {
  const std::filesystem::path p(ply);
  return {ply, std::filesystem::path(p).replace_extension(".eseg").string(),
          std::filesystem::path(p).replace_extension(".points.ply").string()};
}

// Writes the result's files together (all or none) and returns their names
// ("" for a side file this result has none of).
Outputs write_outputs(const models::Segmentation& s, const std::vector<std::string>& class_names, Outputs names) {
  io::StagedFiles files;
  if (!s.is_mesh()) {
    files.add(names.ply, [&](std::ostream& o) { io::write_labelled_points_ply(o, s.points, s.point_labels); });
    files.commit();
    return {names.ply, "", ""};
  }
  std::vector<io::Rgb> colors;
  for (int32_t l : s.face_labels) colors.push_back(io::label_color(l));
  files.add(names.ply, [&](std::ostream& o) { io::write_colored_ply(o, s.vertices, s.faces, colors); });
  if (s.edge_labels.empty())
    names.eseg.clear();
  else
    files.add(names.eseg, [&](std::ostream& o) { io::write_eseg(o, s.edge_labels, class_names); });
  if (s.model_points.empty())
    names.points_ply.clear();
  else
    files.add(names.points_ply,
              [&](std::ostream& o) { io::write_labelled_points_ply(o, s.model_points, s.model_labels); });
  files.commit();
  return names;
}

}  // namespace

Command add_segment_command(CLI::App& app, const Globals& globals) {
  struct Options {
    std::string model, input, out;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("segment", "Segment a mesh or point cloud with a trained model");
  sub->add_option("--model", opt->model, "A segmentation checkpoint (.safetensors)")->required();
  sub->add_option("input", opt->input, "Mesh file (.obj .off .ply .stl), or a point cloud for point models")
      ->required();
  sub->add_option("--out", opt->out,
                  "Coloured mesh or cloud to write (.ply); edge labels go to the same name with .eseg, the points "
                  "a point model labelled to .points.ply")
      ->required()
      ->check(output_named(".ply"));
  sub->add_flag("--json", opt->json, "Print labels, counts and the colour legend as JSON");
  return {sub, [opt, &globals] {
            const Outputs planned = output_names(opt->out);
            for (const std::string& f : {planned.ply, planned.eseg, planned.points_ply})
              check_not_input(f, {opt->input, opt->model});
            const std::unique_ptr<models::Model> model = models::load_model(opt->model);
            const std::vector<std::string>& names = model->class_names();
            const models::Segmentation s = model->segment(opt->input);
            warn(globals, s.warnings);
            const Outputs files = write_outputs(s, names, planned);
            const std::vector<int32_t>& labels = s.is_mesh() ? s.face_labels : s.point_labels;
            const std::string unit = s.is_mesh() ? "faces" : "points";
            const bool edges = !s.edge_labels.empty(), seen = !s.model_points.empty();
            const std::vector<int64_t> count = counts(labels, names.size());
            const std::vector<int64_t> edge_count = counts(s.edge_labels, names.size());
            if (opt->json) {
              nlohmann::ordered_json j = {{"file", opt->input}, {"ply", files.ply}};
              if (edges) j["eseg"] = files.eseg;
              if (!files.points_ply.empty()) j["points_ply"] = files.points_ply;
              j["warnings"] = s.warnings;
              if (seen) j["model_points"] = s.model_labels.size();
              nlohmann::ordered_json& legend = j["legend"] = nlohmann::ordered_json::array();
              for (size_t c = 0; c < names.size(); ++c) {
                nlohmann::ordered_json e = {
                    {"label", names[c]}, {"color", io::color_hex(io::label_color(c))}, {unit, count[c]}};
                if (edges) e["edges"] = edge_count[c];
                legend.push_back(std::move(e));
              }
              if (edges) j["edge_labels"] = names_of(s.edge_labels, names);
              j[s.is_mesh() ? "face_labels" : "point_labels"] = names_of(labels, names);
              print_json(j);
              return;
            }
            out() << printable(opt->input) << ": " << labels.size() << " " << unit;
            if (edges) out() << ", " << s.edge_labels.size() << " edges";
            if (seen) out() << " (the model saw " << s.model_labels.size() << " points)";
            out() << "\nlabel  colour   " << unit << (edges ? "  edges" : "") << "\n";
            for (size_t c = 0; c < names.size(); ++c) {
              out() << printable(names[c]) << "      " << io::color_hex(io::label_color(c)) << "  " << count[c];
              if (edges) out() << "  " << edge_count[c];
              out() << "\n";
            }
            std::string written = files.ply;
            for (const std::string& f : {files.eseg, files.points_ply})
              if (!f.empty()) written += " and " + f;
            log(globals) << "wrote " << written << "\n";
          }};
}

}  // namespace geograd::cli
