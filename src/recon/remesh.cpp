// recon::remesh: the method list, option checks and dispatch (see recon/remesh.h).
#include "geograd/recon/remesh.h"

#include <cmath>

#include "cgal/cgal_recon.h"
#include "dsr_remesh.h"
#include "geograd/core/error.h"

namespace geograd::recon {
namespace {

RemeshOptions with_steps(RemeshOptions options, int default_steps) {
  if (options.steps == 0) options.steps = default_steps;
  return options;
}

// The edge length options ask for: given, or for about target_vertices vertices
// (cgal::edge_for_vertices), or the input's mean edge length.
double target_edge_of(const io::TriangleSoup& mesh, const RemeshOptions& options) {
  if (options.target_edge > 0) return options.target_edge;
  double area = 0, edges = 0;
  for (int64_t f = 0; f < mesh.num_faces(); ++f) {
    const double* p[3];
    for (int k = 0; k < 3; ++k) p[k] = &mesh.vertices[3 * mesh.faces[3 * f + k]];
    double e1[3], e2[3];
    for (int k = 0; k < 3; ++k) e1[k] = p[1][k] - p[0][k], e2[k] = p[2][k] - p[0][k];
    area += 0.5 * std::sqrt(std::pow(e1[1] * e2[2] - e1[2] * e2[1], 2) + std::pow(e1[2] * e2[0] - e1[0] * e2[2], 2) +
                            std::pow(e1[0] * e2[1] - e1[1] * e2[0], 2));
    for (int k = 0; k < 3; ++k) {
      const double* a = p[k];
      const double* b = p[(k + 1) % 3];
      edges += std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
    }
  }
  const double L = options.target_vertices > 0 ? cgal::edge_for_vertices(area, options.target_vertices)
                                                : edges / (3.0 * static_cast<double>(mesh.num_faces()));
  GEOGRAD_CHECK(L > 0 && std::isfinite(L), mesh.source, ": remesh: the mesh has no area");
  return L;
}

}  // namespace

const std::vector<std::pair<std::string, RemeshMethod>>& remesh_methods() {
  static const std::vector<std::pair<std::string, RemeshMethod>> methods = {
      {"isotropic", RemeshMethod::Isotropic},
      {"dsr", RemeshMethod::Dsr},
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
  GEOGRAD_CHECK(options.steps >= 0, mesh.source, ": remesh: ", options.steps, " steps (0 for the method's default)");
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
      GEOGRAD_CHECK(!options.adaptive && !options.align_curvature, mesh.source, ": remesh: the ", method,
                    " method makes uniform edges in no direction; adaptive sizing and curvature alignment need dsr");
      return cgal::isotropic_remesh(mesh, with_steps(options, 5));
    case RemeshMethod::Dsr:
      return dsr_remesh(mesh, with_steps(options, 300), target_edge_of(mesh, options));
  }
  GEOGRAD_CHECK(false, "remesh: method ", method, " has no implementation");
  return {};  // not reached
}

}  // namespace geograd::recon
