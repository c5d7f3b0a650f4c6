#pragma once
// Plane polygons as recon's chart code needs them: a polygon is its corners in order,
// n x 2 coordinates (x0 y0 x1 y1 ...), closed from the last corner back to the first.
#include <vector>

namespace geograd::recon {

// The signed area, positive when the corners run counter-clockwise.
double polygon_area(const std::vector<double>& polygon);

// Whether (x, y) lies inside (even-odd rule; points on a side may go either way).
bool polygon_contains(const std::vector<double>& polygon, double x, double y);

// Whether two sides that are not neighbours touch or cross (then no triangulation of
// the corners tiles it); a polygon of fewer than 3 corners counts as crossing itself.
bool polygon_crosses_itself(const std::vector<double>& polygon);

// The distance from (x, y) to the segment from (ax, ay) to (bx, by).
double segment_distance(double x, double y, double ax, double ay, double bx, double by);

}  // namespace geograd::recon
