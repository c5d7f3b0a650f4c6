// Centroid + unit-sphere normalisation of xyz clouds.
#include "geograd/points/unit_sphere.h"

#include <algorithm>
#include <cmath>

#include "geograd/core/error.h"

namespace geograd::points {

void UnitSphereMap::apply(std::vector<float>& xyz) const {
  for (size_t i = 0; i < xyz.size(); ++i) xyz[i] = static_cast<float>((xyz[i] - centre[i % 3]) * scale);
}

UnitSphereMap fit_unit_sphere(std::vector<float>& xyz, const std::string& source) {
  const int64_t n = static_cast<int64_t>(xyz.size() / 3);
  GEOGRAD_CHECK(n > 0 && xyz.size() % 3 == 0, source, ": the point cloud is empty or not n x 3 (", xyz.size(),
                " values)");
  UnitSphereMap map;
  double* c = map.centre;
  for (int64_t i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d) {
      GEOGRAD_CHECK(std::isfinite(xyz[3 * i + d]), source, ": point ", i, " has a NaN or infinite coordinate");
      c[d] += xyz[3 * i + d];
    }
  for (int d = 0; d < 3; ++d) c[d] /= static_cast<double>(n);
  double r2 = 0;
  for (int64_t i = 0; i < n; ++i) {
    double d2 = 0;
    for (int d = 0; d < 3; ++d) d2 += (xyz[3 * i + d] - c[d]) * (xyz[3 * i + d] - c[d]);
    r2 = std::max(r2, d2);
  }
  GEOGRAD_CHECK(r2 > 0, source, ": all ", n, " points coincide");
  map.scale = 1.0 / std::sqrt(r2);
  map.apply(xyz);
  return map;
}

}  // namespace geograd::points
