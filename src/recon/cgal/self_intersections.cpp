// Intersecting face pairs through CGAL (see cgal_recon.h and recon/mesh_quality.h).
#include <CGAL/Polygon_mesh_processing/self_intersections.h>

#include <iterator>
#include <utility>

#include "cgal_recon.h"
#include "surface_mesh.h"

namespace geograd::recon::cgal {

int64_t self_intersections(const io::TriangleSoup& mesh) {
  std::vector<std::string> repairs;  // what the count is taken on is documented, not reported
  const SurfaceMesh surface = to_surface_mesh(mesh, repairs);
  std::vector<std::pair<SurfaceMesh::Face_index, SurfaceMesh::Face_index>> pairs;
  CGAL::Polygon_mesh_processing::self_intersections(surface, std::back_inserter(pairs));
  int64_t count = 0;
  for (const auto& [f, g] : pairs) count += f != g;  // (f, f): a degenerate face, counted elsewhere
  return count;
}

}  // namespace geograd::recon::cgal
