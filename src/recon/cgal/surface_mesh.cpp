// TriangleSoup <-> CGAL Surface_mesh, with the repairs CGAL needs (see surface_mesh.h).
#include "surface_mesh.h"

#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>

#include <cstddef>

#include "geograd/core/error.h"

namespace geograd::recon::cgal {

namespace PMP = CGAL::Polygon_mesh_processing;

SurfaceMesh to_surface_mesh(const io::TriangleSoup& soup, std::vector<std::string>& repairs) {
  std::vector<Point> points;
  points.reserve(static_cast<size_t>(soup.num_vertices()));
  for (int64_t v = 0; v < soup.num_vertices(); ++v)
    points.emplace_back(soup.vertices[3 * v], soup.vertices[3 * v + 1], soup.vertices[3 * v + 2]);
  std::vector<std::vector<std::size_t>> polygons(static_cast<size_t>(soup.num_faces()));
  for (int64_t f = 0; f < soup.num_faces(); ++f)
    polygons[f] = {static_cast<std::size_t>(soup.faces[3 * f]), static_cast<std::size_t>(soup.faces[3 * f + 1]),
                   static_cast<std::size_t>(soup.faces[3 * f + 2])};

  const size_t points_in = points.size(), polygons_in = polygons.size();
  PMP::repair_polygon_soup(points, polygons);
  if (points.size() < points_in)
    repairs.push_back(soup.source + ": merged or dropped " + std::to_string(points_in - points.size()) +
                      " vertices (duplicate positions, or in no face)");
  if (polygons.size() < polygons_in)
    repairs.push_back(soup.source + ": dropped " + std::to_string(polygons_in - polygons.size()) +
                      " faces (a repeated corner, or a repeated face)");
  GEOGRAD_CHECK(!polygons.empty(), soup.source, ": no faces left after dropping the invalid ones");

  const size_t points_repaired = points.size();
  const std::vector<std::vector<std::size_t>> before = polygons;
  if (!PMP::orient_polygon_soup(points, polygons))
    repairs.push_back(soup.source + ": split " + std::to_string(points.size() - points_repaired) +
                      " vertices apart (non-manifold edges or vertices, or faces no orientation agrees with)");
  size_t flipped = 0;
  for (size_t i = 0; i < polygons.size(); ++i) {
    // A face that got a split-off vertex changed for that reason, not (only) its orientation.
    bool original = true;
    for (std::size_t v : polygons[i]) original = original && v < points_repaired;
    flipped += original && polygons[i] != before[i];
  }
  if (flipped > 0)
    repairs.push_back(soup.source + ": reoriented " + std::to_string(flipped) + " faces to agree with their neighbours");
  GEOGRAD_CHECK(PMP::is_polygon_soup_a_polygon_mesh(polygons), soup.source,
                ": the faces do not form a mesh CGAL can use, even after repair");
  SurfaceMesh mesh;
  PMP::polygon_soup_to_polygon_mesh(points, polygons, mesh);
  return mesh;
}

void from_surface_mesh(const SurfaceMesh& mesh, std::vector<double>& vertices, std::vector<int32_t>& faces) {
  std::vector<int32_t> index(mesh.number_of_vertices() + mesh.number_of_removed_vertices(), -1);
  vertices.clear();
  faces.clear();
  int32_t next = 0;
  for (SurfaceMesh::Vertex_index v : mesh.vertices()) {
    index[v.idx()] = next++;
    const Point& p = mesh.point(v);
    vertices.insert(vertices.end(), {p.x(), p.y(), p.z()});
  }
  for (SurfaceMesh::Face_index f : mesh.faces())
    for (SurfaceMesh::Vertex_index v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) faces.push_back(index[v.idx()]);
}

}  // namespace geograd::recon::cgal
