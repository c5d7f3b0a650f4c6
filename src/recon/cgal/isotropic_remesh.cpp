// RemeshMethod::Isotropic: CGAL's isotropic remeshing with features kept (see
// recon/remesh.h).
#include <CGAL/Polygon_mesh_processing/detect_features.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "cgal_recon.h"
#include "geograd/core/error.h"
#include "surface_mesh.h"

namespace geograd::recon::cgal {

namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using Edge = SurfaceMesh::Edge_index;
using Vertex = SurfaceMesh::Vertex_index;
constexpr const char* kEdgeFeature = "e:geograd_feature";
constexpr const char* kVertexCorner = "v:geograd_corner";

class StageClock {
 public:
  explicit StageClock(RemeshResult& r) : result_(r), start_(std::chrono::steady_clock::now()) {}
  void stage(const char* name) {
    const auto now = std::chrono::steady_clock::now();
    result_.stages.push_back({name, std::chrono::duration<double>(now - start_).count()});
    start_ = now;
  }

 private:
  RemeshResult& result_;
  std::chrono::steady_clock::time_point start_;
};

// Unmarks each group of connected sharp edges shorter in all than the target
// edge: such a fold (a small tent of sharp triangles in a scan, say) cannot be
// drawn at this resolution, and kept as a constraint it could never be
// collapsed, holding slivers around it.
void drop_short_features(SurfaceMesh& mesh, SurfaceMesh::Property_map<Edge, bool> sharp, double target_edge) {
  std::vector<char> seen(mesh.number_of_vertices(), 0);
  for (Vertex start : mesh.vertices()) {
    if (seen[start.idx()]) continue;
    seen[start.idx()] = 1;
    std::vector<Vertex> stack = {start};
    std::vector<Edge> group;
    double length = 0;
    while (!stack.empty()) {
      const Vertex v = stack.back();
      stack.pop_back();
      for (auto h : CGAL::halfedges_around_target(mesh.halfedge(v), mesh)) {
        const Edge e = mesh.edge(h);
        if (!sharp[e]) continue;
        const Vertex w = mesh.source(h);
        if (!seen[w.idx()]) {
          seen[w.idx()] = 1;
          stack.push_back(w);
        }
        if (v < w) {  // each edge once
          group.push_back(e);
          length += PMP::edge_length(h, mesh);
        }
      }
    }
    if (length < target_edge)
      for (Edge e : group) sharp[e] = false;
  }
}

// Marks sharp edges (dihedral angle above sharp_angle_deg) and boundary edges
// as features, and the vertices where feature lines meet (more than two feature
// edges) as corners. The ends of a feature line stay free to slide along it.
void mark_features(SurfaceMesh& mesh, double sharp_angle_deg, double target_edge) {
  auto feature = mesh.add_property_map<Edge, bool>(kEdgeFeature, false).first;
  auto corner = mesh.add_property_map<Vertex, bool>(kVertexCorner, false).first;
  PMP::detect_sharp_edges(mesh, sharp_angle_deg, feature);
  drop_short_features(mesh, feature, target_edge);
  for (Edge e : mesh.edges())
    if (mesh.is_border(e)) feature[e] = true;
  for (Vertex v : mesh.vertices()) {
    int n = 0;
    for (auto h : CGAL::halfedges_around_target(mesh.halfedge(v), mesh)) n += feature[mesh.edge(h)];
    corner[v] = n > 2;
  }
}

// Collapses every edge shorter than min_length whose collapse keeps the mesh
// manifold (the link condition), to the midpoint, or onto a corner. Isotropic
// remeshing leaves such edges where the input folds sharply on itself (a small
// tent in a scan, two sheets split apart at a non-manifold vertex): it refuses
// collapses there that would turn faces over, and projection pulls the vertices
// together; what is left are slivers of a hundredth of a degree.
void collapse_tiny_edges(SurfaceMesh& mesh, double min_length) {
  auto corner = mesh.property_map<Vertex, bool>(kVertexCorner).first;
  for (bool changed = true; changed;) {
    changed = false;
    for (Edge e : mesh.edges()) {
      if (mesh.is_removed(e)) continue;
      const auto h = mesh.halfedge(e);
      const Vertex a = mesh.source(h), b = mesh.target(h);
      if (PMP::edge_length(h, mesh) >= min_length || (corner[a] && corner[b]) ||
          !CGAL::Euler::does_satisfy_link_condition(e, mesh))
        continue;
      const Point p = corner[a] ? mesh.point(a) : corner[b] ? mesh.point(b) : CGAL::midpoint(mesh.point(a), mesh.point(b));
      const bool keep_corner = corner[a] || corner[b];
      const Vertex kept = CGAL::Euler::collapse_edge(e, mesh);
      mesh.point(kept) = p;
      corner[kept] = keep_corner;
      changed = true;
    }
  }
  mesh.collect_garbage();
}

double smallest_angle(const Point& a, const Point& b, const Point& c) {
  return std::min({CGAL::approximate_angle(b, a, c), CGAL::approximate_angle(a, b, c), CGAL::approximate_angle(a, c, b)});
}

// Flips each edge facing an angle above 150 degrees (a cap) where the flip raises
// the smallest angle of its two faces without turning either over. Isotropic
// remeshing flips for valence only, and leaves caps where a feature line bends
// slightly between three of its vertices.
void flip_caps(SurfaceMesh& mesh) {
  auto feature = mesh.property_map<Edge, bool>(kEdgeFeature).first;
  for (Edge e : mesh.edges()) {
    if (feature[e] || mesh.is_border(e)) continue;
    const auto h = mesh.halfedge(e), o = mesh.opposite(h);
    const Vertex a = mesh.source(h), b = mesh.target(h), c = mesh.target(mesh.next(h)), d = mesh.target(mesh.next(o));
    const Point &pa = mesh.point(a), &pb = mesh.point(b), &pc = mesh.point(c), &pd = mesh.point(d);
    if (std::max(CGAL::approximate_angle(pa, pc, pb), CGAL::approximate_angle(pa, pd, pb)) < 150) continue;
    if (CGAL::halfedge(c, d, mesh).second) continue;  // the flipped edge exists: the flip would not be manifold
    const auto n1 = CGAL::normal(pa, pb, pc), n2 = CGAL::normal(pb, pa, pd);
    const auto m1 = CGAL::normal(pa, pd, pc), m2 = CGAL::normal(pb, pc, pd);
    const auto n = n1 + n2;
    if (n * m1 <= 0 || n * m2 <= 0) continue;  // would turn a face over
    if (std::min(smallest_angle(pa, pd, pc), smallest_angle(pb, pc, pd)) <=
        std::min(smallest_angle(pa, pb, pc), smallest_angle(pb, pa, pd)))
      continue;
    CGAL::Euler::flip_edge(h, mesh);
  }
}

// One remeshing of a copy of `input` (its feature maps come along) at edge length L.
SurfaceMesh remesh_once(const SurfaceMesh& input, double L, int steps) {
  SurfaceMesh mesh = input;
  auto feature = mesh.property_map<Edge, bool>(kEdgeFeature).first;
  auto corner = mesh.property_map<Vertex, bool>(kVertexCorner).first;
  // protect_constraints stays false: feature edges are split and collapsed along
  // their own polylines (never flipped, their corners fixed), so a dense feature
  // line does not keep a coarse budget out of reach, and the long constrained
  // edges CGAL's docs warn about (for protected constraints) need no split first.
  PMP::isotropic_remeshing(faces(mesh), L, mesh,
                           PMP::parameters::number_of_iterations(static_cast<unsigned>(steps))
                               .edge_is_constrained_map(feature)
                               .vertex_is_constrained_map(corner)
                               .protect_constraints(false)
                               .relax_constraints(true));
  collapse_tiny_edges(mesh, L / 100);
  flip_caps(mesh);
  return mesh;
}

double mean_edge_length(const SurfaceMesh& mesh) {
  double sum = 0;
  for (Edge e : mesh.edges()) sum += PMP::edge_length(mesh.halfedge(e), mesh);
  return sum / static_cast<double>(mesh.number_of_edges());
}

}  // namespace

RemeshResult isotropic_remesh(const io::TriangleSoup& soup, const RemeshOptions& options) {
  RemeshResult result;
  StageClock clock(result);
  SurfaceMesh input = to_surface_mesh(soup, result.warnings);
  const size_t faces_before = input.number_of_faces();
  const bool all_removed = PMP::remove_degenerate_faces(input);
  input.collect_garbage();
  if (input.number_of_faces() < faces_before)
    result.warnings.push_back(soup.source + ": removed " + std::to_string(faces_before - input.number_of_faces()) +
                              " faces of zero area (collapsing their shortest edges)");
  if (!all_removed) result.warnings.push_back(soup.source + ": some faces of zero area could not be removed");
  GEOGRAD_CHECK(input.number_of_faces() > 0, soup.source, ": no face of non-zero area to remesh");
  clock.stage("repair");

  const int64_t budget = options.target_vertices;
  double L = options.target_edge;
  if (budget > 0) {
    L = edge_for_vertices(PMP::area(input), budget);
  } else if (L <= 0) {
    L = mean_edge_length(input);
  }
  mark_features(input, options.sharp_angle_deg, L);
  clock.stage("sharp_edges");

  constexpr int kMaxPasses = 3;      // the estimate, then at most two corrections
  constexpr double kClose = 0.03;    // near enough to the budget to stop correcting
  SurfaceMesh mesh;
  for (int pass = 1;; ++pass) {
    mesh = remesh_once(input, L, options.steps);
    result.target_edge = L;
    result.passes = pass;
    if (budget <= 0 || pass == kMaxPasses) break;
    const double ratio = static_cast<double>(mesh.number_of_vertices()) / static_cast<double>(budget);
    if (std::abs(ratio - 1) <= kClose) break;
    L *= std::sqrt(ratio);  // vertices scale as 1 / L^2
  }
  clock.stage("remesh");

  from_surface_mesh(mesh, result.vertices, result.faces);
  clock.stage("output");
  return result;
}

}  // namespace geograd::recon::cgal
