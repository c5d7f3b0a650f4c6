// geograd reconstruct INPUT --out OUT.(ply|obj) [--method M] [--json]: a surface
// from a mesh or a point cloud, written atomically, with its size, the time of
// each stage, the shape of its triangles and its self-intersecting face pairs.
//   a mesh:  remeshed (recon/remesh.h): [--target-edge L | --vertices N]
//            [--adaptive] [--align curvature] [--sharp-angle D] [--steps K] [--seed S];
//            dsr's failed charts listed
//   a cloud: cleaned, given oriented normals and meshed (recon/point_surface.h):
//            [--normals keep|estimate] [--outliers P] [--grid-cell L] [--neighbours K],
//            dsr: [--vertices N] [--steps K] [--seed S]; sdf, occupancy: [--steps K]
//            [--seed S] [--resolution R] [--width W] [--batch B], the fit in the summary
#include <chrono>
#include <cstdio>
#include <memory>
#include <ostream>

#include "cli.h"
#include "geograd/core/error.h"
#include "geograd/io/mesh_io.h"
#include "geograd/io/mesh_write.h"
#include "geograd/io/point_io.h"
#include "geograd/recon/mesh_quality.h"
#include "geograd/recon/point_surface.h"
#include "geograd/recon/remesh.h"

namespace geograd::cli {

namespace {

using json = nlohmann::ordered_json;

constexpr double kMaxVertices = 1e7;

// What both kinds of input end with: a mesh, how it was made, and its stages.
struct Surface {
  std::vector<double> vertices;
  std::vector<int32_t> faces;
  std::vector<recon::RemeshStage> stages;
  json details;       // the input kind's own fields, in --json order
  std::string origin; // the text summary's parenthesis
};

// Writes the mesh atomically, then prints the summary (text or --json).
void finish(const std::string& input, const std::string& path, const std::string& method, Surface s, bool as_json) {
  GEOGRAD_CHECK(!s.faces.empty(), input, ": the reconstruction left no faces; nothing written");
  const recon::MeshQuality q = recon::mesh_quality(io::TriangleSoup{path, s.vertices, s.faces, {}});
  const auto start = std::chrono::steady_clock::now();
  if (io::lower_extension(path) == ".obj")
    io::write_obj(path, s.vertices, s.faces);
  else
    io::write_colored_ply(path, s.vertices, s.faces, {});
  s.stages.push_back({"write", std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()});
  double total = 0;
  for (const recon::RemeshStage& st : s.stages) total += st.seconds;
  const int64_t V = static_cast<int64_t>(s.vertices.size() / 3), F = static_cast<int64_t>(s.faces.size() / 3);
  if (as_json) {
    json seconds;
    for (const recon::RemeshStage& st : s.stages) seconds[st.name] = st.seconds;
    seconds["total"] = total;
    json j = {{"file", input}, {"out", path}, {"method", method}};
    for (auto& [k, v] : s.details.items())
      if (k != "warnings") j[k] = v;
    const json quality = {{"vertices", V},
                             {"faces", F},
                             {"min_angle_deg", q.min_angle_deg},
                             {"angles_30_90", q.angles_30_90},
                             {"radius_ratio", q.radius_ratio},
                             {"manifold", q.manifold()},
                             {"boundary_loops", q.boundary_loops},
                             {"self_intersections", q.self_intersections},
                             {"seconds", seconds}};
    for (auto& [k, v] : quality.items()) j[k] = v;
    j["warnings"] = s.details.contains("warnings") ? s.details["warnings"] : json::array();
    print_json(j);
    return;
  }
  std::ostream& o = out();
  o << printable(path) << ": " << V << " vertices, " << F << " faces (" << method << " " << s.origin << ")\n";
  char buf[160];
  std::snprintf(buf, sizeof buf,
                "min angle %.2f deg, angles in [30, 90] %.4f, radius ratio %.4f, %s, %lld boundary loops, %lld "
                "self-intersections\n",
                q.min_angle_deg, q.angles_30_90, q.radius_ratio, q.manifold() ? "manifold" : "not manifold",
                static_cast<long long>(q.boundary_loops), static_cast<long long>(q.self_intersections));
  o << buf;
  if (s.details.contains("failed_charts") && !s.details["failed_charts"].empty())
    o << s.details["failed_charts"].size() << " part(s) not remeshed (charts that failed; the warnings say why)\n";
  o << "seconds:";
  for (const recon::RemeshStage& st : s.stages) {
    std::snprintf(buf, sizeof buf, " %s %.3f", st.name.c_str(), st.seconds);
    o << buf;
  }
  std::snprintf(buf, sizeof buf, ", total %.3f\n", total);
  o << buf;
}

Surface remesh_surface(const io::TriangleSoup& input, const recon::RemeshOptions& options) {
  recon::RemeshResult r = recon::remesh(input, options);
  json failed = json::array();
  for (const recon::RemeshFailure& f : r.failed_charts)
    failed.push_back({{"chart", f.chart}, {"faces", f.faces}, {"reason", f.reason}, {"outcome", f.outcome}});
  Surface s{std::move(r.vertices), std::move(r.faces), std::move(r.stages), {}, {}};
  s.details = {{"input_vertices", input.num_vertices()},
               {"input_faces", input.num_faces()},
               {"target_edge", r.target_edge},
               {"passes", r.passes},
               {"failed_charts", failed},
               {"warnings", r.warnings}};
  char origin[160];
  std::snprintf(origin, sizeof origin, "from %lld vertices, target edge %g, %d %s",
                static_cast<long long>(input.num_vertices()), r.target_edge, r.passes, r.passes == 1 ? "pass" : "passes");
  s.origin = origin;
  return s;
}

Surface cloud_surface(const io::PointCloud& cloud, const recon::PointSurfaceOptions& options) {
  const std::vector<float> x = cloud.xyz.to_vector<float>();
  const std::vector<float> n = cloud.normals.defined() ? cloud.normals.to_vector<float>() : std::vector<float>();
  recon::PointSurfaceResult r = recon::reconstruct_from_points(std::vector<double>(x.begin(), x.end()),
                                                               std::vector<double>(n.begin(), n.end()), options, cloud.source);
  std::vector<std::string> warnings = cloud.warnings;
  warnings.insert(warnings.end(), r.warnings.begin(), r.warnings.end());
  Surface s{std::move(r.vertices), std::move(r.faces), std::move(r.stages), {}, {}};
  s.details = {{"input_points", r.input_points}, {"outliers", r.outliers},     {"simplified", r.simplified},
               {"unoriented", r.unoriented},     {"used_points", r.used_points}, {"spacing", r.spacing},
               {"normals", options.normals == recon::NormalPolicy::Keep ? "kept" : "estimated"},
               {"warnings", warnings}};
  s.origin = "from " + std::to_string(r.used_points) + " of " + std::to_string(r.input_points) + " points, normals " +
             s.details["normals"].get<std::string>();
  if (recon::surface_method_is_learned(options.method)) {
    const recon::NeuralSurfaceOptions& n = options.neural;
    const int steps = options.steps > 0 ? options.steps : n.steps;
    const json fit = {{"steps", steps},           {"batch", n.batch},          {"resolution", n.resolution},
                      {"seed", options.seed},     {"parameters", r.parameters}, {"samples", r.field_samples},
                      {"loss", r.fit_loss}};
    for (auto& [k, v] : fit.items()) s.details[k] = v;
    char line[120];
    std::snprintf(line, sizeof line, ", %lld parameters, %d steps to loss %.5f, grid %d^3",
                  static_cast<long long>(r.parameters), steps, r.fit_loss, n.resolution);
    s.origin += line;
  }
  return s;
}

}  // namespace

Command add_reconstruct_command(CLI::App& app, const Globals& globals) {
  struct Options {
    std::string input, out, method, align = "none", normals;
    recon::RemeshOptions remesh;
    recon::PointSurfaceOptions cloud;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "reconstruct", "A surface with well-shaped triangles: a mesh remeshed to a resolution, or a point cloud meshed");
  sub->add_option("input", opt->input, "Mesh (.obj .off .ply .stl) or point cloud (.ply .pcd .xyz .txt .pts)")
      ->required();
  sub->add_option("--out", opt->out, "Mesh to write (.ply or .obj)")
      ->required()
      ->check(output_named(".ply", true) | output_named(".obj", true));
  std::vector<std::string> names;
  std::string cloud_methods;
  for (const auto& [name, method] : recon::remesh_methods()) names.push_back(name);
  for (const auto& [name, method] : recon::surface_methods())
    names.push_back(name), cloud_methods += (cloud_methods.empty() ? "" : ", ") + name;
  sub->add_option("--method", opt->method,
                  "A mesh: isotropic (CGAL's isotropic remeshing, the baseline; default) or dsr (differentiable surface "
                  "triangulation, chart by chart). A cloud: poisson (CGAL's Poisson reconstruction, watertight; "
                  "default), afront (CGAL's advancing front, through the points), dsr (Poisson's surface remeshed "
                  "by dsr), sdf (DeepSDF's decoder fitted to the cloud's signed distances, marching cubes at level 0) "
                  "or occupancy (an occupancy network's decoder under cross-entropy, marching cubes at 0.5)")
      ->check(CLI::IsMember(names));
  std::vector<CLI::Option*> mesh_only, cloud_only, learned_only;
  CLI::Option* edge = sub->add_option("--target-edge", opt->remesh.target_edge, "Mesh: target edge length")
                          ->check(positive_number());
  mesh_only.push_back(edge);
  sub->add_option("--vertices", opt->remesh.target_vertices,
                  "About this many vertices (within a few percent). A mesh: instead of --target-edge; neither: the "
                  "input's mean edge length. A cloud, dsr: Poisson's count when not given")
      ->check(number_in(4, kMaxVertices))
      ->excludes(edge);
  mesh_only.push_back(sub->add_flag("--adaptive", opt->remesh.adaptive,
                                    "Mesh, dsr: edges following curvature, up to 4.6 times shorter where the surface "
                                    "bends most, at the same vertex budget"));
  mesh_only.push_back(sub->add_option("--align", opt->align,
                                      "Mesh, dsr: none (default) or curvature (edges pulled along the principal "
                                      "curvature directions)")
                          ->check(CLI::IsMember({"none", "curvature"})));
  mesh_only.push_back(sub->add_option("--sharp-angle", opt->remesh.sharp_angle_deg,
                                      "Mesh, isotropic: edges whose faces turn by more than this many degrees are kept "
                                      "as features (default 60; 180: none)")
                          ->check(number_in(0, 180)));
  sub->add_option("--steps", opt->remesh.steps,
                  "isotropic: remeshing rounds (default 5); dsr: optimisation steps per chart (default 300); sdf, "
                  "occupancy: training steps (default 1000)")
      ->check(number_in(1, 100000));
  learned_only.push_back(sub->add_option("--resolution", opt->cloud.neural.resolution,
                                         "Cloud, sdf and occupancy: marching-cubes grid points per axis over the "
                                         "normalised cloud's box (default 128)")
                             ->check(number_in(8, 1024)));
  learned_only.push_back(sub->add_option("--width", opt->cloud.neural.width,
                                         "Cloud, sdf and occupancy: hidden width of the network (default: the "
                                         "paper's, 512 for sdf, 256 for occupancy)")
                             ->check(number_in(8, 4096)));
  learned_only.push_back(sub->add_option("--batch", opt->cloud.neural.batch,
                                         "Cloud, sdf and occupancy: samples per training step (default 16384)")
                             ->check(number_in(1, 1 << 22)));
  sub->add_option("--seed", opt->remesh.seed, "Seed, for methods that draw random numbers (default 0)")
      ->check(seed_value());
  cloud_only.push_back(sub->add_option("--normals", opt->normals,
                                       "Cloud: keep the file's normals (the default when it has them) or estimate "
                                       "them (jet fitting, oriented by a spanning tree)")
                           ->check(CLI::IsMember({"keep", "estimate"})));
  cloud_only.push_back(sub->add_option("--outliers", opt->cloud.outlier_percent,
                                       "Cloud: remove this percentage of points, those farthest from their 24 nearest "
                                       "neighbours (default 0)")
                           ->check(number_in(0, 49.9)));
  cloud_only.push_back(sub->add_option("--grid-cell", opt->cloud.grid_cell,
                                       "Cloud: keep one point per grid cell of this side (default 0: all)")
                           ->check(positive_number()));
  cloud_only.push_back(sub->add_option("--neighbours", opt->cloud.normal_neighbours,
                                       "Cloud: neighbours for normal estimation and orientation (default 18)")
                           ->check(number_in(6, 1000)));
  sub->add_flag("--json", opt->json, "Print the summary as JSON");
  return {sub, [opt, mesh_only, cloud_only, learned_only, cloud_methods, &globals] {
            check_not_input(opt->out, {opt->input});
            const io::PointCloud input = io::read_point_cloud(opt->input);
            const bool mesh = input.is_mesh();
            for (CLI::Option* o : mesh ? cloud_only : mesh_only)
              GEOGRAD_CHECK(o->count() == 0, opt->input, ": ", o->get_name(), " is for ", mesh ? "point clouds" : "meshes",
                            ", and this file is a ", mesh ? "mesh" : "point cloud");
            if (mesh)
              for (CLI::Option* o : learned_only)
                GEOGRAD_CHECK(o->count() == 0, opt->input, ": ", o->get_name(), " is for point clouds, and this file "
                              "is a mesh");
            if (mesh) {
              warn(globals, input.mesh.warnings);
              opt->remesh.method = recon::RemeshMethod::Isotropic;
              bool known = opt->method.empty();
              for (const auto& [name, method] : recon::remesh_methods())
                if (name == opt->method) opt->remesh.method = method, known = true;
              GEOGRAD_CHECK(known, opt->input, ": --method ", opt->method, " reconstructs point clouds, and this file is "
                            "a mesh (for meshes: isotropic, dsr)");
              opt->remesh.align_curvature = opt->align == "curvature";
              opt->remesh.progress = [&globals](const std::string& line) { log(globals) << line << std::endl; };
              Surface s = remesh_surface(input.mesh, opt->remesh);
              warn(globals, s.details["warnings"].get<std::vector<std::string>>());
              return finish(opt->input, opt->out, recon::remesh_method_name(opt->remesh.method), std::move(s), opt->json);
            }
            bool known = opt->method.empty();
            for (const auto& [name, method] : recon::surface_methods())
              if (name == opt->method) opt->cloud.method = method, known = true;
            GEOGRAD_CHECK(known, opt->input, ": --method ", opt->method, " remeshes meshes, and this file is a point "
                          "cloud (for clouds: ", cloud_methods, ")");
            if (!recon::surface_method_is_learned(opt->cloud.method))
              for (CLI::Option* o : learned_only)
                GEOGRAD_CHECK(o->count() == 0, opt->input, ": ", o->get_name(), " is for the learned methods (sdf, "
                              "occupancy), not ", recon::surface_method_name(opt->cloud.method));
            opt->cloud.target_vertices = opt->remesh.target_vertices;
            opt->cloud.steps = opt->remesh.steps;
            opt->cloud.seed = opt->remesh.seed;
            opt->cloud.progress = [&globals](const std::string& line) { log(globals) << line << std::endl; };
            opt->cloud.normals = opt->normals == "estimate" || (opt->normals.empty() && !input.normals.defined())
                                     ? recon::NormalPolicy::Estimate
                                     : recon::NormalPolicy::Keep;
            Surface s = cloud_surface(input, opt->cloud);
            warn(globals, s.details["warnings"].get<std::vector<std::string>>());
            finish(opt->input, opt->out, recon::surface_method_name(opt->cloud.method), std::move(s), opt->json);
          }};
}

}  // namespace geograd::cli
