#pragma once
// geograd's triangle soups as CGAL Surface_mesh and back, for the CGAL code of
// recon (src/recon/cgal/ only: this header includes CGAL).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <string>
#include <vector>

#include "geograd/io/mesh_io.h"

namespace geograd::recon::cgal {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;

// The soup as the manifold, consistently oriented mesh CGAL's algorithms need:
// faces with a repeated corner and repeated faces dropped, vertices in no face
// dropped, vertices of non-manifold edges and vertices split apart and faces
// reoriented (Polygon_mesh_processing's orient_polygon_soup), then boundary edges
// at the same positions glued (stitch_borders). Vertices at one position are not
// merged otherwise: a closed mesh touching itself keeps its topology. Each repair
// that changed something appends a sentence to `repairs`. Errors naming
// soup.source when no face, or no valid mesh, is left.
SurfaceMesh to_surface_mesh(const io::TriangleSoup& soup, std::vector<std::string>& repairs);

// V x 3 vertices and F x 3 faces, in the mesh's order (removed elements skipped).
void from_surface_mesh(const SurfaceMesh& mesh, std::vector<double>& vertices, std::vector<int32_t>& faces);

}  // namespace geograd::recon::cgal
