// CGAL's Poisson surface reconstruction (see cgal_recon.h, recon/point_surface.h).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/poisson_surface_reconstruction.h>
#include <CGAL/property_map.h>

#include <utility>

#include "cgal_recon.h"
#include "surface_mesh.h"

namespace geograd::recon::cgal {

bool poisson_surface(const std::vector<double>& xyz, const std::vector<double>& normals, double spacing,
                     std::vector<double>& vertices, std::vector<int32_t>& faces) {
  using PointWithNormal = std::pair<Kernel::Point_3, Kernel::Vector_3>;
  std::vector<PointWithNormal> p;
  for (size_t i = 0; i < xyz.size() / 3; ++i)
    p.emplace_back(Kernel::Point_3(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]),
                   Kernel::Vector_3(normals[3 * i], normals[3 * i + 1], normals[3 * i + 2]));
  SurfaceMesh mesh;
  if (!CGAL::poisson_surface_reconstruction_delaunay(p.begin(), p.end(), CGAL::First_of_pair_property_map<PointWithNormal>(),
                                                     CGAL::Second_of_pair_property_map<PointWithNormal>(), mesh, spacing))
    return false;
  from_surface_mesh(mesh, vertices, faces);
  return !faces.empty();
}

}  // namespace geograd::recon::cgal
