#include "geograd/recon/lscm.h"

#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_parameterization/LSCM_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/Two_vertices_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/parameterize.h>

#include <exception>

#include "geograd/core/error.h"

namespace geograd::recon {
namespace {
// Parameterisation constructs no new points from predicates: a plain double
// kernel is enough (as CGAL's own parameterisation examples use).
using Kernel = CGAL::Simple_cartesian<double>;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
namespace SMP = CGAL::Surface_mesh_parameterization;
}  // namespace

LscmResult lscm(const std::vector<double>& vertices, const std::vector<int32_t>& faces, int32_t pin_a,
                int32_t pin_b) {
  GEOGRAD_CHECK(vertices.size() % 3 == 0 && faces.size() % 3 == 0, "lscm: ", vertices.size(),
                " vertex coordinates and ", faces.size(), " face indices (expected multiples of 3)");
  const int64_t V = static_cast<int64_t>(vertices.size() / 3);
  for (int32_t i : faces) GEOGRAD_CHECK(i >= 0 && i < V, "lscm: vertex index ", i, " out of range for ", V, " vertices");
  GEOGRAD_CHECK(pin_a >= 0 && pin_a < V && pin_b >= 0 && pin_b < V && pin_a != pin_b, "lscm: pins ", pin_a, " and ",
                pin_b, " must be two distinct vertices of ", V);
  LscmResult out;
  Mesh mesh;
  for (int64_t v = 0; v < V; ++v)
    mesh.add_vertex(Kernel::Point_3(vertices[3 * v], vertices[3 * v + 1], vertices[3 * v + 2]));
  for (size_t f = 0; f + 2 < faces.size(); f += 3) {
    if (mesh.add_face(Mesh::Vertex_index(faces[f]), Mesh::Vertex_index(faces[f + 1]), Mesh::Vertex_index(faces[f + 2])) ==
        Mesh::null_face()) {
      out.error = "face " + std::to_string(f / 3) + " makes the chart non-manifold";
      return out;
    }
  }
  const Mesh::Vertex_index a(pin_a), b(pin_b);
  Mesh::Halfedge_index border = Mesh::null_halfedge();
  for (Mesh::Halfedge_index h : mesh.halfedges())
    if (mesh.is_border(h) && mesh.target(h) == a) border = h;
  if (border == Mesh::null_halfedge() || !mesh.is_border(b)) {
    out.error = "a pinned vertex is not on the boundary";
    return out;
  }
  using Border = SMP::Two_vertices_parameterizer_3<Mesh>;
  using Lscm = SMP::LSCM_parameterizer_3<Mesh, Border>;
  auto uvmap = mesh.add_property_map<Mesh::Vertex_index, Kernel::Point_2>("v:geograd_uv").first;
  SMP::Error_code status = SMP::OK;
  try {  // CGAL's preconditions throw; one chart's failure must not stop the others
    status = SMP::parameterize(mesh, Lscm(Border(a, b)), border, uvmap);
  } catch (const std::exception& e) {
    out.error = std::string("LSCM failed: ") + e.what();
    return out;
  }
  if (status != SMP::OK) {
    out.error = std::string("LSCM failed: ") + SMP::get_error_message(status);
    return out;
  }
  out.uv.resize(2 * V);
  for (int64_t v = 0; v < V; ++v) {
    const Kernel::Point_2& p = uvmap[Mesh::Vertex_index(static_cast<Mesh::size_type>(v))];
    out.uv[2 * v] = p.x();
    out.uv[2 * v + 1] = p.y();
  }
  return out;
}

}  // namespace geograd::recon
