#pragma once
// The regular (weighted Delaunay) triangulation of weighted 2-D points, computed
// exactly by CGAL (Regular_triangulation_2, exact predicates). A weight is a
// squared radius: the power of x with respect to point i is |x - p_i|^2 - w_i.
// A triangle belongs to the triangulation iff every other point has positive
// power with respect to its orthocircle (the circle orthogonal to its three
// weighted points); with equal weights that is the Delaunay triangulation.
// A point whose power cell is empty (outweighed by its neighbours) is hidden:
// it is a vertex of no triangle.
#include <cstdint>
#include <vector>

namespace geograd::recon {

struct RegularTriangulation {
  // T x 3 indices into the input, each triangle counter-clockwise and starting at
  // its smallest index, triangles in ascending order.
  std::vector<int32_t> triangles;
  // The hidden points, ascending. Of points at the same position, all but the
  // heaviest are hidden (equal weights: all but the one with the smallest index).
  std::vector<int32_t> hidden;
};

// points: n x 2 (x0 y0 x1 y1 ...), weights: n. Fewer than three points, or all of
// them on one line, give no triangles (the hidden points are still found).
// Errors: sizes that do not match, a NaN or infinite coordinate or weight (the
// message names the point).
RegularTriangulation regular_triangulation(const std::vector<double>& points, const std::vector<double>& weights);

}  // namespace geograd::recon
