#pragma once
// Least-squares conformal map (Levy et al. 2002) of a topological disc, computed
// by CGAL (Surface_mesh_parameterization::LSCM_parameterizer_3 with
// Two_vertices_parameterizer_3): the two pinned vertices go to (0, 0.5) and
// (1, 0.5), every other vertex is placed by the sparse least-squares solve.
#include <cstdint>
#include <string>
#include <vector>

namespace geograd::recon {

struct LscmResult {
  std::vector<double> uv;  // V x 2, per input vertex; empty when the solve failed
  std::string error;       // why it failed ("" on success)
};

// vertices: V x 3, faces: F x 3 (0-based, consistently oriented, forming one
// disc: connected, one boundary loop, no handles; every vertex used); pin_a,
// pin_b: two distinct boundary vertices (far apart for a well-conditioned map).
// The caller checks the disc; a mesh the half-edge structure refuses, or a solve
// that fails, comes back with `error` set. Errors (thrown): sizes that do not
// match, indices out of range, equal pins.
LscmResult lscm(const std::vector<double>& vertices, const std::vector<int32_t>& faces, int32_t pin_a,
                int32_t pin_b);

}  // namespace geograd::recon
