// geograd charts INPUT --out OUT.obj [--charts N] [--max-vertices N] [--json]:
// the mesh cut into near-developable disc charts, each flattened by LSCM
// (recon/charts.h), written where a person can texture and look at them:
//   OUT.obj         the input's vertices and faces with every chart's UVs packed
//                   side by side into [0, 1]^2 (`vt`, `f v/vt`); faces of no chart
//                   have no texture coordinates
//   OUT.charts.ply  beside it, faces coloured by chart (failed faces dark grey)
// Both are written together or not at all; no chart at all is a failure (exit 1).
#include <chrono>
#include <filesystem>
#include <memory>
#include <ostream>

#include "cli.h"
#include "geograd/core/error.h"
#include "geograd/io/atomic_file.h"
#include "geograd/io/mesh_io.h"
#include "geograd/io/mesh_write.h"
#include "geograd/io/obj_write.h"
#include "geograd/recon/chart_atlas.h"
#include "geograd/recon/charts.h"

namespace geograd::cli {
namespace {

using json = nlohmann::ordered_json;

const io::Rgb kFailedColor = {64, 64, 64};

io::TexturedMesh textured(const io::TriangleSoup& mesh, const recon::Charts& charts) {
  const recon::ChartAtlas atlas = recon::pack_charts(charts.charts);
  io::TexturedMesh m{mesh.vertices, atlas.texcoords, mesh.faces, std::vector<int32_t>(mesh.faces.size(), -1)};
  for (size_t c = 0; c < charts.charts.size(); ++c) {
    const recon::Chart& chart = charts.charts[c];
    for (size_t t = 0; t < chart.faces.size(); ++t)
      for (int k = 0; k < 3; ++k)
        m.face_texcoords[3 * chart.faces[t] + k] = static_cast<int32_t>(atlas.offsets[c] + chart.triangles[3 * t + k]);
  }
  return m;
}

std::vector<io::Rgb> chart_colors(const recon::Charts& charts) {
  std::vector<io::Rgb> colors;
  for (int32_t c : charts.face_chart) colors.push_back(c < 0 ? kFailedColor : io::label_color(c));
  return colors;
}

json distortion_json(double max, double mean) { return {{"max", max}, {"mean", mean}}; }

}  // namespace

Command add_charts_command(CLI::App& app, const Globals& globals) {
  struct Options {
    std::string input, out;
    recon::ChartOptions chart;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "charts", "Cut a mesh into near-developable disc charts and flatten each with LSCM (a UV atlas)");
  sub->add_option("input", opt->input, "Mesh file (.obj .off .ply .stl)")->required();
  sub->add_option("--out", opt->out,
                  "Textured mesh to write (.obj); the faces coloured by chart go to the same name with .charts.ply")
      ->required()
      ->check(output_named(".obj"));
  sub->add_option("--charts", opt->chart.target_charts, "Charts the segmentation aims at (more where --max-vertices asks)")
      ->check(CLI::Range(1, 100000));
  sub->add_option("--max-vertices", opt->chart.max_chart_vertices, "Most vertices in one chart; larger ones are split")
      ->check(CLI::Range(3, 100000000));
  sub->add_option("--max-angle-distortion", opt->chart.max_angle_distortion,
                  "Largest s1 / s2 - 1 of a chart's triangles (singular values of the 3-D to UV map)")
      ->check(positive_number());
  sub->add_option("--max-area-distortion", opt->chart.max_area_distortion,
                  "Largest |log(UV area / 3-D area)| of a chart's triangles")
      ->check(positive_number());
  sub->add_flag("--json", opt->json, "Print the charts' sizes and distortion as JSON");
  return {sub, [opt, &globals] {
            const std::string ply = std::filesystem::path(opt->out).replace_extension(".charts.ply").string();
            check_not_input(opt->out, {opt->input});
            check_not_input(ply, {opt->input});
            const io::TriangleSoup mesh = io::read_mesh(opt->input, {io::PolygonPolicy::FanTriangulate});
            warn(globals, mesh.warnings);
            const auto start = std::chrono::steady_clock::now();
            const recon::Charts charts = recon::make_charts(mesh, opt->chart);
            const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            std::vector<std::string> problems;
            for (const recon::FailedChart& f : charts.failed)
              problems.push_back(opt->input + ": " + std::to_string(f.faces.size()) + " faces in no chart: " + f.reason);
            GEOGRAD_CHECK(!charts.charts.empty(), opt->input, ": no chart could be made",
                          problems.empty() ? "" : " (" + problems.front() + ")");
            warn(globals, problems);
            io::StagedFiles files;
            files.add(opt->out, [&](std::ostream& o) { io::write_textured_obj(o, textured(mesh, charts)); });
            files.add(ply, [&](std::ostream& o) {
              io::write_colored_ply(o, mesh.vertices, mesh.faces, chart_colors(charts));
            });
            files.commit();
            if (opt->json) {
              json j = {{"file", opt->input}, {"obj", opt->out}, {"ply", ply}, {"faces", mesh.num_faces()},
                        {"vertices", mesh.num_vertices()}, {"seconds", seconds}};
              j["warnings"] = mesh.warnings;
              const recon::ChartDistortion all = recon::overall_distortion(charts.charts);
              j["angle_distortion"] = distortion_json(all.max_angle, all.mean_angle);
              j["area_distortion"] = distortion_json(all.max_area, all.mean_area);
              json& list = j["charts"] = json::array();
              for (size_t c = 0; c < charts.charts.size(); ++c) {
                const recon::Chart& ch = charts.charts[c];
                list.push_back({{"faces", ch.faces.size()},
                                {"area", ch.area},
                                {"vertices", ch.vertices.size()},
                                {"boundary_vertices", ch.boundary.size()},
                                {"color", io::color_hex(io::label_color(static_cast<int64_t>(c)))},
                                {"angle_distortion", distortion_json(ch.distortion.max_angle, ch.distortion.mean_angle)},
                                {"area_distortion", distortion_json(ch.distortion.max_area, ch.distortion.mean_area)}});
              }
              json& failed = j["failed_charts"] = json::array();
              for (const recon::FailedChart& f : charts.failed)
                failed.push_back({{"faces", f.faces.size()}, {"reason", f.reason}, {"face_ids", f.faces}});
              print_json(j);
              return;
            }
            std::ostream& o = out();
            const recon::ChartDistortion all = recon::overall_distortion(charts.charts);
            char buf[160];
            std::snprintf(buf, sizeof buf, "angle distortion max %.3f mean %.3f, area distortion max %.3f mean %.3f\n",
                          all.max_angle, all.mean_angle, all.max_area, all.mean_area);
            o << printable(opt->input) << ": " << charts.charts.size() << " charts, " << charts.failed.size()
              << " failed, " << mesh.num_faces() << " faces (" << seconds << " s); " << buf
              << "chart  colour   faces  vertices  angle max/mean  area max/mean\n";
            for (size_t c = 0; c < charts.charts.size(); ++c) {
              const recon::Chart& ch = charts.charts[c];
              std::snprintf(buf, sizeof buf, "%5zu  %s  %5zu  %8zu  %6.3f/%-6.3f   %6.3f/%.3f\n", c,
                            io::color_hex(io::label_color(static_cast<int64_t>(c))).c_str(), ch.faces.size(),
                            ch.vertices.size(), ch.distortion.max_angle, ch.distortion.mean_angle,
                            ch.distortion.max_area, ch.distortion.mean_area);
              o << buf;
            }
            for (const recon::FailedChart& f : charts.failed)
              o << "failed " << f.faces.size() << " faces: " << f.reason << "\n";
            log(globals) << "wrote " << opt->out << " and " << ply << "\n";
          }};
}

}  // namespace geograd::cli
