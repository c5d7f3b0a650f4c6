#pragma once
// Centre a cloud at its centroid and scale it into the unit sphere (the farthest
// point at distance 1): PointNet++ radii (0.1 ... 0.8) assume this.
#include <cstdint>
#include <string>
#include <vector>

namespace geograd::points {

// xyz: n x 3, in place. Errors (naming `source`): empty, non-finite, all points
// in one place.
void normalize_unit_sphere(std::vector<float>& xyz, const std::string& source);

}  // namespace geograd::points
