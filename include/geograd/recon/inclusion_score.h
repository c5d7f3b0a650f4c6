#pragma once
// The soft regular (weighted Delaunay) triangulation of Rakotosaona et al. 2021
// ("Differentiable Surface Triangulation"): for every point i and candidate triangle
// (i, j, k) a score in (0, 1) that is above 1/2 exactly when the triangle belongs to
// the regular triangulation of i's neighbourhood, differentiable in the positions
// and the weights. CGAL's exact triangulation (recon/regular_triangulation.h) is its
// oracle in the tests.
//
// A weight is a squared radius (power of x w.r.t. i: |x - p_i|^2 - w_i). The stages:
//   1. power bisectors: for each of i's K nearest neighbours j, the line of equal
//      power with respect to i and j, as (n, c) with n the unit vector from i to j
//      and n.x + c < 0 on i's side, in coordinates centred on p_i;
//   2. power vertices: for a candidate pair (j, k), the point of equal power with
//      respect to i, j, k (the two bisectors' intersection);
//   3. reduced-cell distance: min over the other neighbours l of -(n_l.x + c_l),
//      positive iff the power vertex lies inside i's power cell computed without j
//      and k, i.e. iff (i, j, k) is a triangle of the regular triangulation (as far as
//      i's K neighbours can tell);
//   4. score = sigmoid(alpha * distance).
// Which neighbours and pairs are candidates is decided without gradient
// (inclusion_candidates), as in the authors' code; the distance work is fused, so
// memory is O(n * T), never the n x T x K tensor the reference builds.
#include <cstdint>
#include <vector>

#include "geograd/recon/op_registry.h"

namespace geograd {
namespace ops {

// points (n, 2), weights (n), neighbours int32 (n, K) -> half-planes (n, K, 3):
// (n_x, n_y, c) of the power bisector of (i, neighbours[i, k]) in coordinates
// centred on p_i. A neighbour at p_i's own position gives (0, 0, -1e10), a
// half-plane that contains everything (no constraint, no gradient).
struct PowerBisectors {
  static constexpr const char* name = "power_bisectors";
  Tensor points, weights, neighbours;
  Tensor forward(const Tensor& points, const Tensor& weights, const Tensor& neighbours);
  std::vector<Tensor> backward(const Tensor& g, Needs n);
};

// half-planes (n, K, 3), pairs int32 (n, T, 2) (indices into the K) -> power
// vertices (n, T, 2), centred on p_i. Nearly parallel bisectors (|sin| < 1e-6)
// and pairs of -1 (no candidate) give the sentinel (1e7, 1e7), without gradient.
struct PowerVertices {
  static constexpr const char* name = "power_vertices";
  Tensor half_planes, pairs;
  Tensor forward(const Tensor& half_planes, const Tensor& pairs);
  std::vector<Tensor> backward(const Tensor& g, Needs n);
};

// vertices (n, T, 2), half-planes (n, K, 3), pairs (n, T, 2) -> (n, T): the
// min over l not in the pair of -(n_l.x + c_l). A sentinel vertex gives -1e6
// (surely outside) and a neighbourhood with no third half-plane +1e10 (surely
// inside), both without gradient. The gradient goes to the minimising half-plane.
struct ReducedCellDistance {
  static constexpr const char* name = "reduced_cell_distance";
  Tensor vertices, half_planes, pairs, argmin;
  Tensor forward(const Tensor& vertices, const Tensor& half_planes, const Tensor& pairs);
  std::vector<Tensor> backward(const Tensor& g, Needs n);
};

}  // namespace ops

namespace recon {

struct InclusionOptions {
  int neighbours = 80;      // K, nearest neighbours in 2-D per point (the method's 80)
  int candidates = 2800;    // T, power vertices kept per point, T / 4 per quadrant
  double sharpness = 1000;  // alpha of the sigmoid (the method's 1000)
  double clip = 0.5;        // backward norm bound after each stage (the method's 0.5)
};

// Which triangles each point scores: computed in float64 without gradient.
struct InclusionCandidates {
  Tensor neighbours;  // int32 (n, K): i's K nearest other points, nearest first
  Tensor pairs;       // int32 (n, T, 2): indices into neighbours[i], -1 where no candidate
};

// K = min(options.neighbours, n - 1) and T = min(options.candidates, K (K - 1) / 2).
// The T pairs whose power vertex lies nearest p_i, T / 4 from each quadrant
// around p_i (so the candidates surround it), any slots a quadrant leaves empty
// filled with the nearest of the rest; pairs of parallel bisectors are never
// candidates. Needs n >= 3 finite points (2-D) and weights of the same count.
InclusionCandidates inclusion_candidates(const Tensor& points, const Tensor& weights,
                                         const InclusionOptions& options = {});

inline Tensor power_bisectors(const Tensor& points, const Tensor& weights, const Tensor& neighbours) {
  return record(ops::PowerBisectors{}, points, weights, neighbours.detach());
}
inline Tensor power_vertices(const Tensor& half_planes, const Tensor& pairs) {
  return record(ops::PowerVertices{}, half_planes, pairs.detach());
}
inline Tensor reduced_cell_distance(const Tensor& vertices, const Tensor& half_planes, const Tensor& pairs) {
  return record(ops::ReducedCellDistance{}, vertices, half_planes, pairs.detach());
}

// The whole chain: (n, T) scores sigmoid(alpha * distance), with the backward norm
// clipped to options.clip after the bisectors, the vertices and the distances.
Tensor inclusion_score(const Tensor& points, const Tensor& weights, const InclusionCandidates& candidates,
                       const InclusionOptions& options = {});

struct SoftTriangles {
  std::vector<int32_t> triangles;  // T x 3, counter-clockwise, smallest index first, ascending
  std::vector<double> scores;      // per triangle: the mean of its three scores
};

// The triangles with score > threshold from each of their three vertices (the
// method's extraction), oriented by the points' positions.
SoftTriangles soft_triangles(const Tensor& points, const Tensor& scores, const InclusionCandidates& candidates,
                             double threshold = 0.5);

}  // namespace recon
}  // namespace geograd
