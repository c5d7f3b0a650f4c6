#pragma once
// Curvature-adaptive edge lengths, Differentiable Surface Triangulation's size
// field: per vertex, the curvature c = |k1| + |k2| is normalised to [0, 1]
// between its 10% and 90% quantiles (kappa; over a spread of at least half the
// 90% quantile and 1 / sqrt(area), so that nearly constant curvature stays nearly
// uniform), smoothed over the vertex graph (10
// rounds of averaging with the neighbours), and the target triangle area is
// proportional to 5e-5 + 1e-3 (1 - kappa): 21 times smaller where the surface
// bends most than where it is flat. The edge scale is its square root (4.6 times
// shorter edges), normalised so that the area-weighted mean of 1 / scale^2 is 1:
// edges of L * scale give about as many vertices as uniform edges of L, so a
// vertex budget still holds.
#include <vector>

#include "geograd/io/mesh_io.h"
#include "geograd/recon/curvature.h"

namespace geograd::recon {

// V scales, each > 0. Vertices the jet fit left out (curvatures.unfitted) and
// vertices no face uses count as flat (a mesh with no fitted vertex: all 1).
// Errors: curvatures of another vertex count, a mesh without area.
std::vector<double> curvature_edge_scale(const io::TriangleSoup& mesh, const PrincipalCurvatures& curvatures);

}  // namespace geograd::recon
