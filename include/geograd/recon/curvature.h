#pragma once
// Principal curvatures and directions per mesh vertex, from CGAL's
// Monge_via_jet_fitting (Cazals and Pouget 2005): a degree-2 height function is
// fitted by least squares to the vertex's k-ring neighbourhood, taken ring by
// ring until it holds at least `min_points` points (the vertex included), and
// its Monge form gives the curvatures.
//
// Conventions: `normal` is the unit normal pointing to the side the faces'
// counter-clockwise winding faces (outward on a consistently oriented closed
// mesh); a curvature is positive where the surface bends away from the normal
// (a sphere of radius r with outward normals: k1 = k2 = 1 / r); k1 >= k2; d1, d2
// are the unit principal directions of k1 and k2, tangent, d1 x d2 = normal.
#include <cstdint>
#include <vector>

#include "geograd/io/mesh_io.h"

namespace geograd::recon {

struct PrincipalCurvatures {
  std::vector<double> k1, k2;          // V
  std::vector<double> d1, d2, normal;  // V x 3
  // Vertices whose neighbourhood could not be fitted (fewer than 6 points, or
  // points on one line): all their values are 0.
  std::vector<int32_t> unfitted;
};

// Errors: min_points below 6 (a degree-2 fit needs 6), max_rings below 1.
PrincipalCurvatures principal_curvatures(const io::TriangleSoup& mesh, int32_t min_points = 15,
                                         int32_t max_rings = 6);

}  // namespace geograd::recon
