// geograd reconstruct INPUT --out OUT.(ply|obj) [--target-edge L | --vertices N]
// [--method M] [--adaptive] [--align curvature] [--steps K] [--seed S] [--json]:
// remeshes INPUT (recon/remesh.h) and writes the result, with its size, the time of
// each stage, the shape of its triangles, its self-intersecting face pairs and the
// charts that failed.
#include <chrono>
#include <cstdio>
#include <memory>
#include <ostream>

#include "cli.h"
#include "geograd/core/error.h"
#include "geograd/io/mesh_io.h"
#include "geograd/io/mesh_write.h"
#include "geograd/recon/mesh_quality.h"
#include "geograd/recon/remesh.h"

namespace geograd::cli {

namespace {

constexpr double kMaxVertices = 1e7;

void write_mesh(const std::string& path, const recon::RemeshResult& r) {
  if (io::lower_extension(path) == ".obj")
    io::write_obj(path, r.vertices, r.faces);
  else
    io::write_colored_ply(path, r.vertices, r.faces, {});
}

}  // namespace

Command add_reconstruct_command(CLI::App& app, const Globals& globals) {
  struct Options {
    std::string input, out;
    recon::RemeshOptions remesh;
    std::string method = recon::remesh_method_name(recon::RemeshMethod::Isotropic);
    std::string align = "none";
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("reconstruct", "Remesh a mesh to a target resolution with well-shaped triangles");
  sub->add_option("input", opt->input, "Mesh file (.obj .off .ply .stl)")->required();
  sub->add_option("--out", opt->out, "Mesh to write (.ply or .obj)")
      ->required()
      ->check(output_named(".ply", true) | output_named(".obj", true));
  CLI::Option* edge = sub->add_option("--target-edge", opt->remesh.target_edge, "Target edge length")
                          ->check(positive_number());
  sub->add_option("--vertices", opt->remesh.target_vertices,
                  "About this many vertices (within a few percent), instead of --target-edge; neither: the input's "
                  "mean edge length")
      ->check(number_in(4, kMaxVertices))
      ->excludes(edge);
  std::vector<std::string> names;
  for (const auto& [name, method] : recon::remesh_methods()) names.push_back(name);
  sub->add_option("--method", opt->method,
                  "Remeshing method: isotropic (CGAL's isotropic remeshing, the baseline; default) or dsr "
                  "(differentiable surface triangulation, chart by chart)")
      ->check(CLI::IsMember(names));
  sub->add_flag("--adaptive", opt->remesh.adaptive,
               "dsr: edges following curvature, up to 4.6 times shorter where the surface bends most, at the same "
               "vertex budget");
  sub->add_option("--align", opt->align, "dsr: none (default) or curvature (edges pulled along the principal curvature "
                                         "directions)")
      ->check(CLI::IsMember({"none", "curvature"}));
  sub->add_option("--sharp-angle", opt->remesh.sharp_angle_deg,
                  "Edges whose faces turn by more than this many degrees are kept as features (default 60; 180: "
                  "none)")
      ->check(number_in(0, 180));
  sub->add_option("--steps", opt->remesh.steps,
                  "isotropic: remeshing rounds (default 5); dsr: optimisation steps per chart (default 300)")
      ->check(number_in(1, 100000));
  sub->add_option("--seed", opt->remesh.seed, "Seed, for methods that draw random numbers (default 0)")
      ->check(seed_value());
  sub->add_flag("--json", opt->json, "Print the summary as JSON");
  return {sub, [opt, &globals] {
            check_not_input(opt->out, {opt->input});
            for (const auto& [name, method] : recon::remesh_methods())
              if (name == opt->method) opt->remesh.method = method;
            opt->remesh.align_curvature = opt->align == "curvature";
            opt->remesh.progress = [&globals](const std::string& line) { log(globals) << line << std::endl; };
            const io::TriangleSoup input = io::read_mesh(opt->input, {io::PolygonPolicy::FanTriangulate});
            warn(globals, input.warnings);
            recon::RemeshResult r = recon::remesh(input, opt->remesh);
            warn(globals, r.warnings);
            GEOGRAD_CHECK(r.num_faces() > 0, opt->input, ": remeshing left no faces; nothing written");
            const recon::MeshQuality q = recon::mesh_quality(io::TriangleSoup{opt->out, r.vertices, r.faces, {}});
            const auto start = std::chrono::steady_clock::now();
            write_mesh(opt->out, r);
            r.stages.push_back({"write", std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()});
            double total = 0;
            for (const recon::RemeshStage& s : r.stages) total += s.seconds;

            if (opt->json) {
              nlohmann::ordered_json seconds, failed = nlohmann::ordered_json::array();
              for (const recon::RemeshStage& s : r.stages) seconds[s.name] = s.seconds;
              seconds["total"] = total;
              for (const recon::RemeshFailure& f : r.failed_charts)
                failed.push_back({{"chart", f.chart}, {"faces", f.faces}, {"reason", f.reason}, {"outcome", f.outcome}});
              print_json({{"file", opt->input},
                          {"out", opt->out},
                          {"method", recon::remesh_method_name(opt->remesh.method)},
                          {"input_vertices", input.num_vertices()},
                          {"input_faces", input.num_faces()},
                          {"vertices", r.num_vertices()},
                          {"faces", r.num_faces()},
                          {"target_edge", r.target_edge},
                          {"passes", r.passes},
                          {"min_angle_deg", q.min_angle_deg},
                          {"angles_30_90", q.angles_30_90},
                          {"radius_ratio", q.radius_ratio},
                          {"manifold", q.manifold()},
                          {"self_intersections", q.self_intersections},
                          {"seconds", seconds},
                          {"failed_charts", failed},
                          {"warnings", r.warnings}});
              return;
            }
            std::ostream& o = out();
            o << printable(opt->out) << ": " << r.num_vertices() << " vertices, " << r.num_faces() << " faces ("
              << recon::remesh_method_name(opt->remesh.method) << " from " << input.num_vertices()
              << " vertices, target edge " << r.target_edge << ", " << r.passes << (r.passes == 1 ? " pass" : " passes")
              << ")\n";
            char buf[128];
            std::snprintf(buf, sizeof buf,
                          "min angle %.2f deg, angles in [30, 90] %.4f, radius ratio %.4f, %s, %lld self-intersections\n",
                          q.min_angle_deg, q.angles_30_90, q.radius_ratio, q.manifold() ? "manifold" : "not manifold",
                          static_cast<long long>(q.self_intersections));
            o << buf;
            if (!r.failed_charts.empty())
              o << r.failed_charts.size() << " part(s) not remeshed (charts that failed; the warnings say why)\n";
            o << "seconds:";
            for (const recon::RemeshStage& s : r.stages) {
              std::snprintf(buf, sizeof buf, " %s %.3f", s.name.c_str(), s.seconds);
              o << buf;
            }
            std::snprintf(buf, sizeof buf, ", total %.3f\n", total);
            o << buf;
          }};
}

}  // namespace geograd::cli
