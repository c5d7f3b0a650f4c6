#pragma once
// The constrained Delaunay triangulation of a simple polygon and points inside it,
// computed exactly by CGAL (Constrained_Delaunay_triangulation_2, exact predicates):
// the triangulation that keeps every polygon side as an edge and is otherwise as
// Delaunay as those sides allow. The differentiable remesher's last resort for a
// chart whose optimised points its regular triangulations cannot tile (a narrow or
// strongly non-convex chart, whose sides a plain Delaunay triangulation crosses).
#include <cstdint>
#include <vector>

namespace geograd::recon {

// points: n x 2; the first b (>= 3) form a simple counter-clockwise polygon, the rest
// lie inside it. Returns the triangles inside the polygon (T x 3 indices into points,
// counter-clockwise). Points outside the polygon or on one already inserted are in
// no triangle. Errors: sizes, a non-finite coordinate, b < 3, a polygon whose sides
// cross.
std::vector<int32_t> constrained_delaunay(const std::vector<double>& points, int64_t b);

}  // namespace geograd::recon
