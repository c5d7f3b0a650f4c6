// recon::remesh: the method list, option checks and dispatch (see recon/remesh.h).
#include "geograd/recon/remesh.h"

#include <cmath>

#include "cgal/cgal_recon.h"
#include "geograd/core/error.h"

namespace geograd::recon {

const std::vector<std::pair<std::string, RemeshMethod>>& remesh_methods() {
  static const std::vector<std::pair<std::string, RemeshMethod>> methods = {
      {"isotropic", RemeshMethod::Isotropic},
  };
  return methods;
}

const std::string& remesh_method_name(RemeshMethod method) {
  for (const auto& [name, m] : remesh_methods())
    if (m == method) return name;
  GEOGRAD_CHECK(false, "remesh: unknown method ", static_cast<int>(method));
  return remesh_methods().front().first;  // not reached
}

RemeshResult remesh(const io::TriangleSoup& mesh, const RemeshOptions& options) {
  const std::string& method = remesh_method_name(options.method);
  GEOGRAD_CHECK(std::isfinite(options.target_edge) && options.target_edge >= 0, mesh.source, ": remesh: target edge ",
                options.target_edge, " is not a length (give one above 0, or 0 for none)");
  GEOGRAD_CHECK(options.target_vertices >= 0, mesh.source, ": remesh: target of ", options.target_vertices,
                " vertices (give one above 0, or 0 for none)");
  GEOGRAD_CHECK(options.target_edge == 0 || options.target_vertices == 0, mesh.source,
                ": remesh: a target edge length and a vertex count are both given; give one");
  GEOGRAD_CHECK(options.steps >= 1, mesh.source, ": remesh: ", options.steps, " steps (need at least 1)");
  GEOGRAD_CHECK(std::isfinite(options.sharp_angle_deg) && options.sharp_angle_deg >= 0 &&
                    options.sharp_angle_deg <= 180,
                mesh.source, ": remesh: sharp-edge angle ", options.sharp_angle_deg, " is not in [0, 180] degrees");
  GEOGRAD_CHECK(mesh.num_faces() > 0, mesh.source, ": remesh: the mesh has no faces");
  for (double x : mesh.vertices) GEOGRAD_CHECK(std::isfinite(x), mesh.source, ": a vertex coordinate is NaN or infinite");
  for (int32_t v : mesh.faces)
    GEOGRAD_CHECK(v >= 0 && v < mesh.num_vertices(), mesh.source, ": face vertex index ", v, " out of range (",
                  mesh.num_vertices(), " vertices)");
  switch (options.method) {
    case RemeshMethod::Isotropic:
      GEOGRAD_CHECK(!options.adaptive, mesh.source, ": remesh: the ", method,
                    " method makes uniform edges; adaptive sizing needs another method");
      return cgal::isotropic_remesh(mesh, options);
  }
  GEOGRAD_CHECK(false, "remesh: method ", method, " has no implementation");
  return {};  // not reached
}

}  // namespace geograd::recon
