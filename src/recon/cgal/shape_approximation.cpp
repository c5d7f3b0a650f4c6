#include "geograd/recon/shape_approximation.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_approximation/approximate_triangle_mesh.h>

#include <algorithm>
#include <map>

#include "geograd/core/error.h"

namespace geograd::recon {
namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
}  // namespace

PlanarRegions approximate_planar_regions(const std::vector<double>& vertices, const std::vector<int32_t>& faces,
                                         int32_t target, int32_t iterations) {
  GEOGRAD_CHECK(vertices.size() % 3 == 0 && faces.size() % 3 == 0, "approximate_planar_regions: ", vertices.size(),
                " vertex coordinates and ", faces.size(), " face indices (expected multiples of 3)");
  GEOGRAD_CHECK(target >= 1 && iterations >= 0, "approximate_planar_regions: target ", target, " and iterations ",
                iterations, " (expected >= 1 and >= 0)");
  const size_t V = vertices.size() / 3, F = faces.size() / 3;
  for (int32_t i : faces)
    GEOGRAD_CHECK(i >= 0 && static_cast<size_t>(i) < V, "approximate_planar_regions: vertex index ", i,
                  " out of range for ", V, " vertices");
  Mesh mesh;
  for (size_t v = 0; v < V; ++v)
    mesh.add_vertex(Kernel::Point_3(vertices[3 * v], vertices[3 * v + 1], vertices[3 * v + 2]));
  PlanarRegions out;
  out.face_region.assign(F, -1);
  std::vector<int64_t> input_face;  // mesh face index -> input face
  for (size_t f = 0; f < F; ++f) {
    const Mesh::Vertex_index a(faces[3 * f]), b(faces[3 * f + 1]), c(faces[3 * f + 2]);
    if (a == b || b == c || a == c) continue;
    if (mesh.add_face(a, b, c) != Mesh::null_face()) input_face.push_back(static_cast<int64_t>(f));
  }
  if (input_face.empty()) return out;

  auto proxy = mesh.add_property_map<Mesh::Face_index, std::size_t>("f:geograd_proxy", 0).first;
  namespace VSA = CGAL::Surface_mesh_approximation;
  VSA::approximate_triangle_mesh(mesh, CGAL::parameters::seeding_method(VSA::HIERARCHICAL)
                                           .max_number_of_proxies(std::min<size_t>(target, input_face.size()))
                                           .number_of_iterations(iterations)
                                           .face_proxy_map(proxy));
  // Proxies renumbered densely in the order of their first face.
  std::map<std::size_t, int32_t> dense;
  for (Mesh::Face_index f : mesh.faces()) {
    const int32_t next = static_cast<int32_t>(dense.size());
    out.face_region[input_face[f.idx()]] = dense.emplace(proxy[f], next).first->second;
  }
  out.regions = static_cast<int32_t>(dense.size());
  return out;
}

}  // namespace geograd::recon
