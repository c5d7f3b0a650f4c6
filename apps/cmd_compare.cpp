// geograd compare A B [--samples N] [--threshold T] [--seed S] [--json]: how far
// apart two meshes are (sampled Chamfer L1 / L2, Hausdorff, normal consistency,
// F-score; recon/mesh_compare.h) and what each is like (triangle shape, topology,
// self-intersections; recon/mesh_quality.h).
#include <cstdio>
#include <functional>
#include <memory>
#include <ostream>

#include "cli.h"
#include "geograd/io/mesh_io.h"
#include "geograd/recon/mesh_compare.h"

namespace geograd::cli {

namespace {

using json = nlohmann::ordered_json;

constexpr double kMaxSamples = 1e7;  // per surface: about 10 s of queries

const char* const kJsonLayout =
    "--json prints one object: the distances as numbers (chamfer_l1, chamfer_l2, hausdorff, normal_consistency, "
    "fscore, threshold, samples), and each per-mesh quantity as {\"a\": ..., \"b\": ...} (vertices, faces, "
    "degenerate_faces, min_angle_deg, angles_30_90, radius_ratio, manifold, boundary_loops, components, genus, "
    "self_intersections, curvature_alignment, alignment_angle_deg: the edges against A's principal curvature "
    "directions). genus is null for a mesh with a non-manifold edge or vertex.\n";

// One per-mesh row: its JSON key, its text label and how to show a value.
struct Row {
  const char* key;
  const char* label;
  std::function<json(const recon::MeshQuality&, const recon::CurvatureAlignment&)> value;
};

const std::vector<Row>& rows() {
  static const std::vector<Row> r = {
      {"vertices", "vertices", [](const auto& q, const auto&) { return json(q.vertices); }},
      {"faces", "faces", [](const auto& q, const auto&) { return json(q.faces); }},
      {"degenerate_faces", "degenerate faces", [](const auto& q, const auto&) { return json(q.degenerate_faces); }},
      {"min_angle_deg", "min angle (deg)", [](const auto& q, const auto&) { return json(q.min_angle_deg); }},
      {"angles_30_90", "angles in [30, 90]", [](const auto& q, const auto&) { return json(q.angles_30_90); }},
      {"radius_ratio", "radius ratio 2r/R", [](const auto& q, const auto&) { return json(q.radius_ratio); }},
      {"manifold", "manifold", [](const auto& q, const auto&) { return json(q.manifold()); }},
      {"boundary_loops", "boundary loops", [](const auto& q, const auto&) { return json(q.boundary_loops); }},
      {"components", "components", [](const auto& q, const auto&) { return json(q.components); }},
      {"genus", "genus", [](const auto& q, const auto&) { return q.has_genus ? json(q.genus) : json(nullptr); }},
      {"self_intersections", "self-intersections", [](const auto& q, const auto&) { return json(q.self_intersections); }},
      {"curvature_alignment", "curvature alignment", [](const auto&, const auto& a) { return json(a.measure); }},
      {"alignment_angle_deg", "  edge to d1 (deg)", [](const auto&, const auto& a) { return json(a.angle_deg); }},
  };
  return r;
}

std::string text(const json& v) {
  if (v.is_null()) return "-";
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  if (v.is_number_float()) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v.get<double>());
    return buf;
  }
  return v.dump();
}

std::string pad(std::string s, size_t width) {
  if (s.size() < width) s.resize(width, ' ');
  return s;
}

void print_text(const recon::MeshComparison& c, const std::string& a, const std::string& b) {
  std::ostream& o = out();
  o << "A: " << printable(a) << "\nB: " << printable(b) << "\n" << c.samples << " samples per surface, threshold "
    << text(c.threshold) << "\n";
  const std::vector<std::pair<const char*, double>> distances = {
      {"chamfer L1", c.chamfer_l1},   {"chamfer L2", c.chamfer_l2}, {"hausdorff", c.hausdorff},
      {"normal consistency", c.normal_consistency}, {"F-score", c.fscore}, {"  precision (B near A)", c.precision},
      {"  recall (A near B)", c.recall}};
  for (const auto& [label, v] : distances) o << "  " << pad(label, 24) << text(v) << "\n";
  o << "  " << pad("", 24) << pad("A", 12) << "B\n";
  for (const Row& r : rows()) o << "  " << pad(r.label, 24) << pad(text(r.value(c.a, c.alignment_a)), 12) << text(r.value(c.b, c.alignment_b)) << "\n";
}

}  // namespace

Command add_compare_command(CLI::App& app, const Globals& globals) {
  struct Options {
    std::string a, b;
    recon::CompareOptions compare;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("compare", "Measure how far apart two meshes are, and what each is like");
  sub->add_option("a", opt->a, "The reference mesh (.obj .off .ply .stl)")->required();
  sub->add_option("b", opt->b, "The mesh to compare with it")->required();
  sub->add_option("--samples", opt->compare.samples, "Points sampled on each surface (default 100000)")
      ->check(number_in(1, kMaxSamples));
  sub->add_option("--threshold", opt->compare.threshold,
                  "F-score distance (default: 1% of the diagonal of A's bounding box)")
      ->check(positive_number());
  sub->add_option("--seed", opt->compare.seed, "Sampling seed (default 0)")->check(seed_value());
  sub->add_flag("--json", opt->json, "Print the results as JSON");
  sub->footer(kJsonLayout);
  return {sub, [opt, &globals] {
            const io::MeshReadOptions polygons{io::PolygonPolicy::FanTriangulate};
            const io::TriangleSoup a = io::read_mesh(opt->a, polygons), b = io::read_mesh(opt->b, polygons);
            warn(globals, a.warnings);
            warn(globals, b.warnings);
            const recon::MeshComparison c = recon::compare_meshes(a, b, opt->compare);
            if (!opt->json) return print_text(c, opt->a, opt->b);
            json j = {{"chamfer_l1", c.chamfer_l1},
                      {"chamfer_l2", c.chamfer_l2},
                      {"hausdorff", c.hausdorff},
                      {"normal_consistency", c.normal_consistency},
                      {"fscore", c.fscore},
                      {"threshold", c.threshold},
                      {"samples", c.samples}};
            for (const Row& r : rows()) j[r.key] = {{"a", r.value(c.a, c.alignment_a)}, {"b", r.value(c.b, c.alignment_b)}};
            print_json(j);
          }};
}

}  // namespace geograd::cli
