// Surfaces from point clouds: option checks, the preparation stages and the method
// dispatch (see recon/point_surface.h; the CGAL calls are in src/recon/cgal/).
#include "geograd/recon/point_surface.h"

#include <chrono>
#include <cmath>

#include "cgal/cgal_recon.h"
#include "geograd/core/error.h"
#include "unused_vertices.h"

namespace geograd::recon {
namespace {

constexpr int64_t kMinPoints = 10;
constexpr int kSpacingNeighbours = 6;
constexpr double kSparseVoxels = 4;  // learned: a mean spacing beyond this many voxels is warned about

using Clock = std::chrono::steady_clock;

bool all_coincide(const std::vector<double>& xyz) {
  for (size_t i = 3; i < xyz.size(); ++i)
    if (xyz[i] != xyz[i % 3]) return false;
  return true;
}

// Dsr: Poisson's surface remeshed by the differentiable triangulation.
void refine(PointSurfaceResult& r, const PointSurfaceOptions& o, const std::string& source) {
  RemeshOptions remesh_options;
  remesh_options.method = RemeshMethod::Dsr;
  remesh_options.target_vertices = o.target_vertices > 0 ? o.target_vertices : r.num_vertices();
  remesh_options.steps = o.steps;
  remesh_options.seed = o.seed;
  remesh_options.progress = o.progress;
  io::TriangleSoup poisson;
  poisson.source = source + " (its Poisson surface)";
  poisson.vertices = std::move(r.vertices);
  poisson.faces = std::move(r.faces);
  RemeshResult m = remesh(poisson, remesh_options);
  r.vertices = std::move(m.vertices);
  r.faces = std::move(m.faces);
  r.stages.insert(r.stages.end(), m.stages.begin(), m.stages.end());
  r.warnings.insert(r.warnings.end(), m.warnings.begin(), m.warnings.end());
}

// Sdf, Occupancy: a network fitted to the prepared cloud, meshed by marching cubes.
void fit(PointSurfaceResult& r, const std::vector<double>& xyz, const std::vector<double>& normals,
         const PointSurfaceOptions& o, const std::string& source) {
  NeuralSurfaceOptions n = o.neural;
  if (o.steps > 0) n.steps = o.steps;
  n.seed = o.seed;
  n.progress = o.progress;
  const NeuralField field = o.method == SurfaceMethod::Sdf ? NeuralField::SignedDistance : NeuralField::Occupancy;
  NeuralSurfaceResult f = fit_neural_surface(field, xyz, normals, n, source);
  r.vertices = std::move(f.vertices);
  r.faces = std::move(f.faces);
  r.stages.insert(r.stages.end(), f.stages.begin(), f.stages.end());
  r.fit_loss = f.loss;
  r.parameters = f.parameters;
  r.field_samples = f.samples;
  if (r.spacing > kSparseVoxels * f.voxel)
    r.warnings.push_back("the cloud is sparse for a grid of " + std::to_string(n.resolution) +
                         " points per axis: its points are " + std::to_string(r.spacing / f.voxel) +
                         " voxels apart on average (the surface between them is the network's guess; a lower "
                         "--resolution gives a coarser but no less faithful mesh)");
}

}  // namespace

const std::vector<std::pair<std::string, SurfaceMethod>>& surface_methods() {
  static const std::vector<std::pair<std::string, SurfaceMethod>> methods = {
      {"poisson", SurfaceMethod::Poisson},
      {"afront", SurfaceMethod::AdvancingFront},
      {"dsr", SurfaceMethod::Dsr},
      {"sdf", SurfaceMethod::Sdf},
      {"occupancy", SurfaceMethod::Occupancy},
  };
  return methods;
}

const std::string& surface_method_name(SurfaceMethod method) {
  for (const auto& [name, m] : surface_methods())
    if (m == method) return name;
  GEOGRAD_CHECK(false, "reconstruct: unknown surface method ", static_cast<int>(method));
  return surface_methods().front().first;  // not reached
}

bool surface_method_is_learned(SurfaceMethod method) {
  return method == SurfaceMethod::Sdf || method == SurfaceMethod::Occupancy;
}

PointSurfaceResult reconstruct_from_points(const std::vector<double>& xyz_in, const std::vector<double>& normals_in,
                                           const PointSurfaceOptions& o, const std::string& source) {
  GEOGRAD_CHECK(std::isfinite(o.outlier_percent) && o.outlier_percent >= 0 && o.outlier_percent < 50, source,
                ": reconstruct: outlier share ", o.outlier_percent, "% is not in [0, 50)");
  GEOGRAD_CHECK(std::isfinite(o.grid_cell) && o.grid_cell >= 0, source, ": reconstruct: grid cell ", o.grid_cell,
                " is not a length (0 for no simplification)");
  GEOGRAD_CHECK(o.normal_neighbours >= 6 && o.normal_neighbours <= 1000, source, ": reconstruct: ",
                o.normal_neighbours, " normal neighbours (give 6 to 1000)");
  GEOGRAD_CHECK(o.method == SurfaceMethod::Dsr || o.target_vertices == 0, source,
                ": reconstruct: vertex counts are for dsr; ", surface_method_name(o.method),
                surface_method_is_learned(o.method) ? " meshes at its grid's resolution"
                                                    : " meshes at the cloud's own spacing");
  GEOGRAD_CHECK(o.method == SurfaceMethod::Dsr || surface_method_is_learned(o.method) || o.steps == 0, source,
                ": reconstruct: steps are for dsr, sdf and occupancy; ", surface_method_name(o.method),
                " takes none");
  GEOGRAD_CHECK(o.target_vertices >= 0 && o.steps >= 0, source, ": reconstruct: ", o.target_vertices,
                " vertices and ", o.steps, " steps (0 for the defaults)");
  GEOGRAD_CHECK(xyz_in.size() % 3 == 0 && (normals_in.empty() || normals_in.size() == xyz_in.size()), source,
                ": reconstruct: ", xyz_in.size(), " coordinates and ", normals_in.size(), " normal components");
  for (double x : xyz_in) GEOGRAD_CHECK(std::isfinite(x), source, ": a point coordinate is NaN or infinite");
  const bool keep_normals = o.normals == NormalPolicy::Keep;
  GEOGRAD_CHECK(!keep_normals || !normals_in.empty(), source, ": the file has no normals to keep (estimate them)");
  PointSurfaceResult r;
  r.input_points = static_cast<int64_t>(xyz_in.size() / 3);
  GEOGRAD_CHECK(r.input_points >= kMinPoints, source, ": ", r.input_points, " points; a surface needs at least ",
                kMinPoints);
  std::vector<double> xyz = xyz_in, normals = keep_normals ? normals_in : std::vector<double>();

  auto stage = [&](const char* name, auto&& work) {
    const auto t = Clock::now();
    work();
    r.stages.push_back({name, std::chrono::duration<double>(Clock::now() - t).count()});
  };
  stage("outliers", [&] {
    if (o.outlier_percent > 0) r.outliers = cgal::remove_outliers(xyz, normals, o.outlier_percent);
  });
  stage("simplify", [&] {
    if (o.grid_cell > 0) r.simplified = cgal::grid_simplify(xyz, normals, o.grid_cell);
  });
  GEOGRAD_CHECK(static_cast<int64_t>(xyz.size() / 3) >= kMinPoints, source, ": ", xyz.size() / 3,
                " points left after removing outliers and simplifying; a surface needs at least ", kMinPoints);
  GEOGRAD_CHECK(!all_coincide(xyz), source, ": all ", xyz.size() / 3, " points are at one position; no surface");
  stage("normals", [&] {
    if (!keep_normals) r.unoriented = cgal::estimate_oriented_normals(xyz, normals, o.normal_neighbours);
  });
  if (r.unoriented > 0)
    r.warnings.push_back(std::to_string(r.unoriented) + " points whose normals could not be oriented (not reached "
                         "by the spanning tree of their " + std::to_string(o.normal_neighbours) +
                         " neighbours) were dropped");
  r.used_points = static_cast<int64_t>(xyz.size() / 3);
  GEOGRAD_CHECK(r.used_points >= kMinPoints, source, ": ", r.used_points,
                " points with oriented normals; a surface needs at least ", kMinPoints);
  r.spacing = cgal::average_spacing(xyz, kSpacingNeighbours);
  if (surface_method_is_learned(o.method)) {
    fit(r, xyz, normals, o, source);
    return r;
  }
  bool found = false;
  stage("surface", [&] {
    found = o.method == SurfaceMethod::AdvancingFront ? cgal::advancing_front_surface(xyz, r.vertices, r.faces)
                                                      : cgal::poisson_surface(xyz, normals, r.spacing, r.vertices, r.faces);
  });
  GEOGRAD_CHECK(found, source, ": ", surface_method_name(o.method), " found no surface in ", r.used_points,
                " points", o.method != SurfaceMethod::AdvancingFront ? " (are the normals consistently oriented?)" : "");
  drop_unused_vertices(r.vertices, r.faces);
  if (o.method == SurfaceMethod::Dsr) refine(r, o, source);
  return r;
}

}  // namespace geograd::recon
