#pragma once
// What recon's CGAL code (src/recon/cgal/*.cpp, compiled with CGAL's flags) gives
// the rest of recon, in plain types: this header includes no CGAL.
#include <cmath>
#include <cstdint>
#include <vector>

#include "geograd/io/mesh_io.h"
#include "geograd/recon/remesh.h"

namespace geograd::recon::cgal {

// For each query point (n x 3), the distance to the nearest point of the mesh's
// surface and the face that point lies on (an AABB tree over the faces of
// non-zero area), and that point. The mesh must have such a face and valid indices.
struct ClosestFaces {
  std::vector<double> distance;  // n
  std::vector<int32_t> face;     // n, indices into mesh.faces
  std::vector<double> point;     // n x 3
};
ClosestFaces closest_faces(const io::TriangleSoup& mesh, const std::vector<float>& points);
ClosestFaces closest_faces(const io::TriangleSoup& mesh, const std::vector<double>& points);

// Pairs of faces intersecting other than in a shared edge or vertex (see
// recon/mesh_quality.h for what is counted on a non-manifold mesh).
int64_t self_intersections(const io::TriangleSoup& mesh);

// The edge length of equilateral triangles covering `area` with about `vertices`
// vertices: side L has area sqrt(3)/4 L^2, and a closed mesh has V = F / 2.
inline double edge_for_vertices(double area, int64_t vertices) {
  return std::sqrt(2 * area / (std::sqrt(3.0) * static_cast<double>(vertices)));
}

// Point-cloud preparation and surfaces (recon/point_surface.h), points N x 3 and
// normals N x 3 as flat arrays. Each preparation step works in place and returns
// how many points it removed.
int64_t remove_outliers(std::vector<double>& xyz, std::vector<double>& normals, double percent);
int64_t grid_simplify(std::vector<double>& xyz, std::vector<double>& normals, double cell);
// Estimates normals (replacing `normals`) and orients them; drops the unoriented.
int64_t estimate_oriented_normals(std::vector<double>& xyz, std::vector<double>& normals, int neighbours);
double average_spacing(const std::vector<double>& xyz, int neighbours);
// false when the method found no surface.
bool poisson_surface(const std::vector<double>& xyz, const std::vector<double>& normals, double spacing,
                     std::vector<double>& vertices, std::vector<int32_t>& faces);
bool advancing_front_surface(const std::vector<double>& xyz, std::vector<double>& vertices,
                             std::vector<int32_t>& faces);

// recon::remesh with RemeshMethod::Isotropic (options already checked).
RemeshResult isotropic_remesh(const io::TriangleSoup& mesh, const RemeshOptions& options);

}  // namespace geograd::recon::cgal
