// geograd segment --model MODEL INPUT --out OUT.ply [--json]: per-edge and
// per-face labels of a mesh, a coloured PLY (faces coloured by label) and, beside
// it, OUT.eseg with one label per edge in MeshCNN's edge order (label values as
// in the training data's .eseg files). With a point model (by the checkpoint's
// architecture) the input is a point cloud or mesh: OUT.ply is the mesh with its
// faces coloured by label (and OUT.points.ply the points the model labelled), or
// every point of the cloud coloured and carrying an int `label`
// (models/points/inference.h: how labels reach the whole input).
#include <filesystem>
#include <memory>
#include <ostream>

#include "cli.h"
#include "geograd/io/atomic_file.h"
#include "geograd/io/mesh_write.h"
#include "geograd/models/meshcnn/inference.h"
#include "geograd/models/points/inference.h"

namespace geograd::cli {

namespace {
void segment_points(const std::string& model_path, const std::string& input, const std::string& ply, bool json,
                    const Globals& globals) {
  models::points::PointModel model = models::points::load_point_model(model_path);
  const models::points::CloudSegmentation s = models::points::segment_file(model, input);
  warn(globals, s.warnings);
  const std::vector<int32_t>& labels = s.is_mesh() ? s.face_labels : s.input_labels;
  // A mesh: OUT.ply with its faces coloured, and the points the model labelled beside it.
  const std::string points_ply = std::filesystem::path(ply).replace_extension(".points.ply").string();
  if (s.is_mesh()) {
    std::vector<io::Rgb> colors;
    for (int32_t l : labels) colors.push_back(io::label_color(l));
    io::write_colored_ply(ply, s.vertices, s.faces, colors);
    io::write_labelled_points_ply(points_ply, s.points, s.labels);
  } else {
    io::write_labelled_points_ply(ply, s.input_points, labels);
  }
  const char* unit = s.is_mesh() ? "faces" : "points";
  const size_t C = model.class_names.size();
  std::vector<int64_t> count(C, 0);
  for (int32_t l : labels) ++count[l];
  if (json) {
    nlohmann::ordered_json legend = nlohmann::ordered_json::array();
    for (size_t c = 0; c < C; ++c)
      legend.push_back({{"label", model.class_names[c]}, {"color", io::color_hex(io::label_color(c))}, {unit, count[c]}});
    std::vector<std::string> names;
    for (int32_t l : labels) names.push_back(model.class_names[l]);
    nlohmann::ordered_json j = {{"file", input}, {"ply", ply}};
    if (s.is_mesh()) j["points_ply"] = points_ply;
    j["warnings"] = s.warnings;
    j["model_points"] = s.labels.size();
    j["legend"] = legend;
    j[s.is_mesh() ? "face_labels" : "point_labels"] = names;
    print_json(j);
    return;
  }
  out() << input << ": " << labels.size() << " " << unit << " (the model saw " << s.labels.size()
        << " points)\nlabel  colour   " << unit << "\n";
  for (size_t c = 0; c < C; ++c)
    out() << model.class_names[c] << "      " << io::color_hex(io::label_color(c)) << "  " << count[c] << "\n";
  log(globals) << "wrote " << ply << (s.is_mesh() ? " and " + points_ply : std::string()) << "\n";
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
  sub->add_option("--out", opt->out, "Coloured mesh to write (.ply); labels go to the same name with .eseg")
      ->required();
  sub->add_flag("--json", opt->json, "Print labels, counts and the colour legend as JSON");
  return {sub, [opt, &globals] {
            if (models::points::is_point_checkpoint(opt->model))
              return segment_points(opt->model, opt->input, opt->out, opt->json, globals);
            models::meshcnn::MeshModel model = models::meshcnn::load_model(opt->model);
            const models::meshcnn::Segmentation s = models::meshcnn::segment(model, opt->input);
            warn(globals, s.warnings);
            std::vector<io::Rgb> colors;
            for (int32_t l : s.face_labels) colors.push_back(io::label_color(l));
            io::write_colored_ply(opt->out, s.vertices, s.faces, colors);
            const std::string eseg = std::filesystem::path(opt->out).replace_extension(".eseg").string();
            std::string lines;
            for (int32_t l : s.edge_labels) lines += model.class_names[l] + "\n";
            io::write_file_atomically(eseg, lines);

            const size_t C = model.class_names.size();
            std::vector<int64_t> face_count(C, 0), edge_count(C, 0);
            for (int32_t l : s.face_labels) ++face_count[l];
            for (int32_t l : s.edge_labels) ++edge_count[l];
            if (opt->json) {
              nlohmann::ordered_json legend = nlohmann::ordered_json::array();
              for (size_t c = 0; c < C; ++c)
                legend.push_back({{"label", model.class_names[c]}, {"color", io::color_hex(io::label_color(c))},
                                  {"faces", face_count[c]}, {"edges", edge_count[c]}});
              std::vector<std::string> edge_names, face_names;
              for (int32_t l : s.edge_labels) edge_names.push_back(model.class_names[l]);
              for (int32_t l : s.face_labels) face_names.push_back(model.class_names[l]);
              print_json({{"file", opt->input}, {"ply", opt->out}, {"eseg", eseg}, {"warnings", s.warnings},
                          {"legend", legend}, {"edge_labels", edge_names}, {"face_labels", face_names}});
              return;
            }
            out() << opt->input << ": " << s.faces.size() / 3 << " faces, " << s.edge_labels.size() << " edges\n";
            out() << "label  colour   faces  edges\n";
            for (size_t c = 0; c < C; ++c)
              out() << model.class_names[c] << "      " << io::color_hex(io::label_color(c)) << "  " << face_count[c]
                    << "  " << edge_count[c] << "\n";
            log(globals) << "wrote " << opt->out << " and " << eseg << "\n";
          }};
}

}  // namespace geograd::cli
