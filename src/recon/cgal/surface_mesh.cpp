// TriangleSoup <-> CGAL Surface_mesh, with the repairs CGAL needs (see surface_mesh.h).
#include "surface_mesh.h"

#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/stitch_borders.h>

#include <cstddef>

#include "geograd/core/error.h"

namespace geograd::recon::cgal {

namespace PMP = CGAL::Polygon_mesh_processing;

SurfaceMesh to_surface_mesh(const io::TriangleSoup& soup, std::vector<std::string>& repairs) {
  std::vector<Point> points;
  points.reserve(static_cast<size_t>(soup.num_vertices()));
  for (int64_t v = 0; v < soup.num_vertices(); ++v)
    points.emplace_back(soup.vertices[3 * v], soup.vertices[3 * v + 1], soup.vertices[3 * v + 2]);
  std::vector<std::vector<std::size_t>> polygons;
  polygons.reserve(static_cast<size_t>(soup.num_faces()));
  int64_t repeated = 0;
  for (int64_t f = 0; f < soup.num_faces(); ++f) {
    const int32_t* c = &soup.faces[3 * f];
    if (c[0] == c[1] || c[1] == c[2] || c[0] == c[2]) {
      ++repeated;
      continue;
    }
    polygons.push_back({static_cast<std::size_t>(c[0]), static_cast<std::size_t>(c[1]), static_cast<std::size_t>(c[2])});
  }
  if (repeated > 0)
    repairs.push_back(soup.source + ": dropped " + std::to_string(repeated) + " faces with a repeated corner");
  // Vertices at one position stay apart, as the file has them (a closed mesh may
  // touch itself); only boundaries are glued below (stitch_borders).
  const size_t duplicates = PMP::merge_duplicate_polygons_in_polygon_soup(points, polygons);
  if (duplicates > 0)
    repairs.push_back(soup.source + ": dropped " + std::to_string(duplicates) + " repeated faces");
  GEOGRAD_CHECK(!polygons.empty(), soup.source, ": no faces left after dropping the invalid ones");
  PMP::remove_isolated_points_in_polygon_soup(points, polygons);

  const size_t points_in = points.size();
  const std::vector<std::vector<std::size_t>> before = polygons;
  if (!PMP::orient_polygon_soup(points, polygons))
    repairs.push_back(soup.source + ": split " + std::to_string(points.size() - points_in) +
                      " vertices apart (non-manifold edges or vertices, or faces no orientation agrees with)");
  size_t flipped = 0;
  for (size_t i = 0; i < polygons.size(); ++i) {
    // A face that got a split-off vertex changed for that reason, not (only) its orientation.
    bool original = true;
    for (std::size_t v : polygons[i]) original = original && v < points_in;
    flipped += original && polygons[i] != before[i];
  }
  if (flipped > 0)
    repairs.push_back(soup.source + ": reoriented " + std::to_string(flipped) + " faces to agree with their neighbours");
  GEOGRAD_CHECK(PMP::is_polygon_soup_a_polygon_mesh(polygons), soup.source,
                ": the faces do not form a mesh CGAL can use, even after repair");
  SurfaceMesh mesh;
  PMP::polygon_soup_to_polygon_mesh(points, polygons, mesh);
  // Boundary edges with the same end positions are one edge written twice (a
  // seam, a soup of separate triangles): glued where that keeps the mesh manifold.
  const std::size_t stitched = PMP::stitch_borders(mesh);
  if (stitched > 0) {
    mesh.collect_garbage();
    repairs.push_back(soup.source + ": glued " + std::to_string(stitched) +
                      " pairs of boundary edges at the same positions");
  }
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
