#pragma once
// Differentiable remeshing of one chart (Rakotosaona et al. 2021, with a vertex
// budget the authors' code lacks): the chart's interior is resampled in its UV plane
// at the target edge length, then the interior points' 2-D positions and all points'
// weights are optimised with Adam so that the soft regular triangulation
// (recon/inclusion_score.h), lifted to 3-D through the chart's parameterisation,
// has equilateral triangles of the target size away from the frozen boundary. The
// result is extracted from the scores and checked; where the soft triangles do not
// tile the chart, CGAL's exact regular triangulation of the learned weights is used,
// and where that does not either (its triangles cross the sides of a narrow or
// non-convex chart), the constrained Delaunay triangulation of the same points.
//
// Units: the work is done with lengths divided by the target edge length, so the
// method's constants become: sharpness 10 per edge length (the authors' 1000 at
// their spacing of ~0.01), boundary-repulsion range 0.8 edge lengths, Adam's
// learning rate 0.01 edge lengths per step.
#include <cstdint>
#include <string>
#include <vector>

#include "geograd/recon/inclusion_score.h"

namespace geograd::recon {

// A chart: its triangle mesh in UV and in 3-D (the UVs at the 3-D scale, so that UV
// lengths are close to 3-D lengths), and the samples of its boundary that the remesh
// keeps (shared with the neighbouring charts, counter-clockwise in UV, each inside or
// on the chart's UV mesh).
struct ChartDomain {
  std::vector<double> uv;            // m x 2
  std::vector<double> xyz;           // m x 3
  std::vector<int32_t> faces;        // f x 3, counter-clockwise in UV
  std::vector<double> boundary_uv;   // b x 2
  std::vector<double> boundary_xyz;  // b x 3
};

struct ChartRemeshOptions {
  double target_edge = 0;  // in 3-D units, > 0
  int steps = 300;
  uint64_t seed = 0;
  int refresh = 10;  // steps between recomputing candidates and UV faces
};

struct ChartRemeshResult {
  // Output vertices: the b boundary samples first (in order), then the interior.
  std::vector<double> xyz;      // n x 3
  std::vector<double> uv;       // n x 2
  std::vector<int32_t> faces;   // counter-clockwise in UV
  bool exact_fallback = false;        // the soft triangles did not tile the chart
  bool constrained_fallback = false;  // nor did the exact regular triangulation
  double initial_loss = 0, final_loss = 0;
};

// The soft triangulation's settings during a remesh: 16 neighbours and 48 candidate
// triangles per point (the method's 80 and 2800 are sized for any point set; the
// remesher's points are blue noise, whose regular triangles lie among far fewer,
// which tests/recon/inclusion_score_test.cpp checks against CGAL), sharpness 10 per
// target edge length.
InclusionOptions chart_inclusion_options();

// Throws geograd::Error (message names the problem) for a domain that cannot be
// remeshed: fewer than 3 boundary samples, a boundary that is not a simple
// counter-clockwise polygon, or no triangulation that tiles it.
ChartRemeshResult remesh_chart(const ChartDomain& domain, const ChartRemeshOptions& options);

// Faces (counter-clockwise) tile the polygon made by the first b points (in order)
// when: every face has positive area, each polygon edge is an edge of exactly one
// face, every other edge of exactly two, and the face areas sum to the polygon's.
// Returns "" or what is wrong.
std::string check_tiling(const std::vector<double>& uv, int64_t b, const std::vector<int32_t>& faces);

}  // namespace geograd::recon
