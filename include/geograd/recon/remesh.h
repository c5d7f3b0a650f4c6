#pragma once
// Remeshing a triangle mesh to a given resolution with well-shaped triangles.
//
// RemeshMethod::Dsr is Differentiable Surface Triangulation (Rakotosaona et al.
// 2021) with a vertex budget: the mesh is cut into charts (recon/charts.h), their
// shared boundaries are sampled once at the target edge length
// (recon/chart_boundaries.h), each chart's interior is resampled and optimised
// (recon/chart_remesh.h; charts in parallel, one thread each) and the charts are
// stitched along the shared samples. Faces no chart took are kept as they are (a
// warning says how many and why); a chart the optimisation cannot tile is filled
// from its boundary samples alone (a warning names it); both are listed in
// RemeshResult::failed_charts. `adaptive` makes the edge length follow curvature
// (recon/size_field.h: boundaries sampled, interiors seeded and triangle areas
// aimed at the local length, the vertex count kept); `align_curvature` adds the
// method's alignment loss towards the principal directions (recon/chart_remesh.h;
// measured by recon/curvature_alignment.h). Both fit principal curvatures
// (recon/curvature.h) first, the stage "curvature". A clean-up pass ends it
// (recon/mesh_relax.h: short-edge collapses down to the vertex budget, flips
// between nearly coplanar faces, tangential relaxation projected onto the input,
// sharp edges kept as for Isotropic), because the charts' seams, corners and
// narrow strips, where the optimisation cannot move the shared boundary samples,
// are where its triangles are worst.
//
// RemeshMethod::Isotropic is the baseline: CGAL's isotropic remeshing
// (Polygon_mesh_processing::isotropic_remeshing: split edges longer than 4/3 of
// the target, collapse those shorter than 4/5, flip towards valence 6, tangential
// relaxation, projection back onto the input), `steps` rounds of it. Boundaries
// and sharp edges (dihedral angle above `sharp_angle_deg`) are constrained: they
// stay on their polylines, are split and collapsed only along them, and their
// corners (vertices with other than two constrained edges) do not move.
// Before remeshing, the input is repaired as CGAL requires, each repair reported
// in RemeshResult::warnings: faces with a repeated corner or repeated faces
// dropped, non-manifold edges and vertices split apart, faces reoriented
// consistently, boundary edges at the same positions glued, zero-area faces
// removed (vertices at one position are otherwise kept apart, as the file has
// them). Where the input folds sharply on itself, edges shorter than 1/100 of the
// target are collapsed after remeshing. Several connected
// components are remeshed together (each keeps its own surface).
//
// Resolution: target_edge, or target_vertices (about that many vertices: the
// edge length of equilateral triangles covering the area with V = F / 2, as for a
// closed mesh, then corrected by the measured vertex count, at most twice, so the
// result lands within a few percent), or neither (the input's mean edge length).
//
// Deterministic: the same input and options give the same mesh.
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "geograd/io/mesh_io.h"

namespace geograd::recon {

enum class RemeshMethod { Isotropic, Dsr };

// Every method by its command-line name, in --help order: the one list the CLI
// reads.
const std::vector<std::pair<std::string, RemeshMethod>>& remesh_methods();
const std::string& remesh_method_name(RemeshMethod method);

struct RemeshOptions {
  RemeshMethod method = RemeshMethod::Isotropic;
  double target_edge = 0;       // > 0: this edge length
  int64_t target_vertices = 0;  // > 0: about this many vertices (not with target_edge)
  bool adaptive = false;        // edge length following curvature (recon/size_field.h; Dsr only)
  bool align_curvature = false; // edges pulled along the principal curvature directions (Dsr only)
  uint64_t seed = 0;            // for methods that draw random numbers (Isotropic draws none)
  int steps = 0;                // 0: the method's default. Isotropic: rounds of split / collapse / flip /
                                // relax (5); Dsr: Adam steps per chart (300)
  double sharp_angle_deg = 60;  // edges whose faces turn by more are kept as features (Isotropic,
                                // and the vertices on them by Dsr's clean-up pass)
  // Called with a line of progress (Dsr: as each chart is done, with an ETA); may be empty.
  std::function<void(const std::string&)> progress;
};

struct RemeshStage {
  std::string name;  // e.g. "repair", "sharp_edges", "remesh"
  double seconds = 0;
};

// A part of the input a method could not remesh, and what became of it.
struct RemeshFailure {
  int64_t chart = -1;   // its chart, or -1 for faces no chart could take
  int64_t faces = 0;    // input faces in it
  std::string reason;
  std::string outcome;  // e.g. "kept as they are", "filled from its boundary samples"
};

struct RemeshResult {
  std::vector<double> vertices;       // V x 3
  std::vector<int32_t> faces;         // F x 3
  std::vector<std::string> warnings;  // what was repaired in the input, and each failed chart
  std::vector<RemeshFailure> failed_charts;
  std::vector<RemeshStage> stages;    // in order
  double target_edge = 0;             // the edge length the last pass aimed at
  int passes = 0;                     // remeshing passes (more than 1 when correcting towards target_vertices)

  int64_t num_vertices() const { return static_cast<int64_t>(vertices.size() / 3); }
  int64_t num_faces() const { return static_cast<int64_t>(faces.size() / 3); }
};

// Errors (geograd::Error naming mesh.source): both or a negative target, steps
// below 1, an option the method does not take, an input with no face of non-zero
// area or one CGAL cannot make a surface of.
RemeshResult remesh(const io::TriangleSoup& mesh, const RemeshOptions& options);

}  // namespace geograd::recon
