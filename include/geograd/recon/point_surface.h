#pragma once
// Surfaces from point clouds (scans): the cloud is cleaned and given oriented
// normals, then a classical surface reconstruction with CGAL makes a mesh.
//
// Preparation, in order (each stage timed, each removal counted):
//   1. outliers: CGAL remove_outliers, the `outlier_percent` % of points whose mean
//      distance to their 24 nearest neighbours is largest (0: none removed);
//   2. simplification: CGAL grid_simplify_point_set, one point per occupied cell of
//      side `grid_cell` (0: off);
//   3. normals: `Keep` the file's (refused when it has none) or `Estimate` them by
//      jet fitting over `normal_neighbours` neighbours (CGAL jet_estimate_normals)
//      and orient them along a minimum spanning tree (CGAL mst_orient_normals); the
//      points it cannot orient are dropped and counted.
// Surfaces:
//   Poisson          CGAL's Poisson reconstruction (Kazhdan et al. 2006) meshed by the
//                    Delaunay refinement of its implicit function at the cloud's
//                    average spacing (6 neighbours); watertight, smooths noise, needs
//                    consistently oriented normals
//   AdvancingFront   CGAL's advancing-front reconstruction (Cohen-Steiner and Da 2004):
//                    interpolates the points themselves (no normals needed), keeps
//                    detail and noise, leaves holes where sampling is sparse
//   Dsr              Poisson's surface remeshed by the differentiable surface
//                    triangulation (recon/remesh.h, RemeshMethod::Dsr) at
//                    `target_vertices` (0: as many as Poisson's mesh has): the same
//                    surface with well-shaped triangles, stages of both
//   Sdf, Occupancy   learned implicit surfaces (recon/neural_surface.h): DeepSDF's
//                    decoder on signed distances along the oriented normals, or an
//                    occupancy network's on inside / outside labels, fitted to this
//                    one cloud and meshed by marching cubes; closed
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "geograd/recon/neural_surface.h"
#include "geograd/recon/remesh.h"

namespace geograd::recon {

enum class SurfaceMethod { Poisson, AdvancingFront, Dsr, Sdf, Occupancy };
enum class NormalPolicy { Estimate, Keep };

// Every method by its command-line name ("poisson", "afront", "dsr", "sdf", "occupancy"):
// the one list the CLI reads.
const std::vector<std::pair<std::string, SurfaceMethod>>& surface_methods();
const std::string& surface_method_name(SurfaceMethod method);
// Whether the method fits a network (Sdf, Occupancy: it reads PointSurfaceOptions::neural).
bool surface_method_is_learned(SurfaceMethod method);

struct PointSurfaceOptions {
  SurfaceMethod method = SurfaceMethod::Poisson;
  NormalPolicy normals = NormalPolicy::Estimate;
  double outlier_percent = 0;  // in [0, 50)
  double grid_cell = 0;        // >= 0; 0: no simplification
  int normal_neighbours = 18;  // in [6, 1000]
  int64_t target_vertices = 0; // Dsr: about this many vertices (0: Poisson's count)
  int steps = 0;               // Dsr: Adam steps per chart; learned: training steps (0: the default)
  uint64_t seed = 0;           // Dsr, learned
  std::function<void(const std::string&)> progress;  // Dsr: a line per chart; learned: per step; may be empty
  // Learned methods: the fit and the grid (its steps, seed and progress come from the fields above).
  NeuralSurfaceOptions neural;
};

struct PointSurfaceResult {
  std::vector<double> vertices;       // V x 3
  std::vector<int32_t> faces;         // F x 3
  int64_t input_points = 0, outliers = 0, simplified = 0, unoriented = 0;  // removed at each stage
  int64_t used_points = 0;            // what the surface was made from
  double spacing = 0;                 // mean distance to the 6 nearest neighbours, after preparation
  std::vector<RemeshStage> stages;    // "outliers", "simplify", "normals", "surface" (Dsr: then the remesh's;
                                      // learned: "samples", "fit", "field", "marching_cubes" instead of "surface")
  double fit_loss = 0;                // learned: the loss at the end of the fit
  int64_t parameters = 0, field_samples = 0;  // learned: the network's size, its training samples
  std::vector<std::string> warnings;

  int64_t num_vertices() const { return static_cast<int64_t>(vertices.size() / 3); }
  int64_t num_faces() const { return static_cast<int64_t>(faces.size() / 3); }
};

// xyz: N x 3; normals: N x 3 or empty. Errors (geograd::Error naming `source`):
// options out of range, non-finite coordinates, fewer than 10 points (before or
// after preparation), Keep without normals, a reconstruction that gives no surface,
// target_vertices for a method other than Dsr, steps for Poisson or AdvancingFront.
PointSurfaceResult reconstruct_from_points(const std::vector<double>& xyz, const std::vector<double>& normals,
                                           const PointSurfaceOptions& options, const std::string& source);

}  // namespace geograd::recon
