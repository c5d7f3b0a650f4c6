// CGAL's advancing-front surface reconstruction (see cgal_recon.h,
// recon/point_surface.h): triangles over the input points themselves.
#include <CGAL/Advancing_front_surface_reconstruction.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <array>
#include <iterator>

#include "cgal_recon.h"

namespace geograd::recon::cgal {

bool advancing_front_surface(const std::vector<double>& xyz, std::vector<double>& vertices,
                             std::vector<int32_t>& faces) {
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  std::vector<Kernel::Point_3> p;
  for (size_t i = 0; i < xyz.size() / 3; ++i) p.emplace_back(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
  std::vector<std::array<std::size_t, 3>> facets;
  CGAL::advancing_front_surface_reconstruction(p.begin(), p.end(), std::back_inserter(facets));
  vertices = xyz;
  faces.clear();
  for (const auto& f : facets)
    for (std::size_t v : f) faces.push_back(static_cast<int32_t>(v));
  return !faces.empty();
}

}  // namespace geograd::recon::cgal
