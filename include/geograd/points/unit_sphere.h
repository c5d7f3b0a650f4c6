#pragma once
// Centre a cloud at its centroid and scale it into the unit sphere (the farthest
// point at distance 1): PointNet++ radii (0.1 ... 0.8) assume this.
#include <cstdint>
#include <string>
#include <vector>

namespace geograd::points {

// The map x -> (x - centre) * scale.
struct UnitSphereMap {
  double centre[3] = {0, 0, 0};
  double scale = 1;
  void apply(std::vector<float>& xyz) const;  // n x 3, in place
};

// xyz: n x 3, in place; returns the map it applied (to carry other points of the
// same object into the cloud's frame). Errors (naming `source`): empty,
// non-finite, all points in one place.
UnitSphereMap fit_unit_sphere(std::vector<float>& xyz, const std::string& source);

}  // namespace geograd::points
