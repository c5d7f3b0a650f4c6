#pragma once
// Variational shape approximation (Cohen-Steiner, Alliez, Desbrun 2004) of a
// triangle mesh by planar proxies, computed by CGAL (Surface_mesh_approximation,
// L21 metric: the error of a face is its area times the squared distance between
// its normal and the proxy's normal, so a region gathers faces of one orientation).
// Seeding is CGAL's hierarchical one (deterministic), followed by Lloyd
// iterations; every connected component gets at least one proxy.
#include <cstdint>
#include <vector>

namespace geograd::recon {

struct PlanarRegions {
  // Per input face: its region in [0, regions), or -1 for a face the half-edge
  // mesh could not take (it would make an edge or vertex non-manifold, or it
  // repeats a vertex).
  std::vector<int32_t> face_region;
  int32_t regions = 0;
};

// vertices: V x 3, faces: F x 3 (0-based); target: the number of proxies wanted
// (at least 1; a mesh with more components gets one per component, one with fewer
// faces gets one per face); iterations: Lloyd relaxations after seeding.
// Errors: sizes that do not match, an index out of range.
PlanarRegions approximate_planar_regions(const std::vector<double>& vertices, const std::vector<int32_t>& faces,
                                         int32_t target, int32_t iterations = 20);

}  // namespace geograd::recon
