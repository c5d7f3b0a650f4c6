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
// learning rate 0.01 edge lengths per step. With a size field (ChartDomain::
// edge_scale) the interior is seeded at the local edge length, each triangle's
// area is measured against the local target, and the repulsion range follows it.
//
// Curvature alignment (ChartDomain::direction): for each point, over the edges from
// it of its candidate triangles (unit 3-D vectors, weighted by the scores), a soft
// maximum of their dot products with the direction and one of their negatives,
// both raised: one edge along the direction each way, as the method's loss does;
// weighted by the anisotropy, since where the principal curvatures are nearly
// equal the direction is noise.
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
  // Optional per-vertex fields of the chart's mesh (m entries per vertex, or empty):
  std::vector<double> edge_scale;  // m: the local edge length over target_edge (recon/size_field.h); empty: 1
  // m x 3: the principal direction (recon/curvature.h's d1) the triangles' edges are
  // pulled towards (the method's curvature alignment); empty: no alignment.
  std::vector<double> direction;
  std::vector<double> anisotropy;  // m: how much the direction means there, in [0, 1]; with direction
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
