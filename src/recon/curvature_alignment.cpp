#include "geograd/recon/curvature_alignment.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "cgal/cgal_recon.h"
#include "geograd/core/error.h"

namespace geograd::recon {
namespace {

constexpr double kMinAnisotropy = 0.5;
constexpr double kPi = 3.14159265358979323846;

double distance2(const std::vector<double>& a, int64_t i, const std::vector<double>& b, int64_t j) {
  double d = 0;
  for (int k = 0; k < 3; ++k) d += (a[3 * i + k] - b[3 * j + k]) * (a[3 * i + k] - b[3 * j + k]);
  return d;
}

}  // namespace

CurvatureAlignment curvature_alignment(const io::TriangleSoup& mesh, const io::TriangleSoup& reference,
                                       const PrincipalCurvatures& curvatures) {
  const int64_t V = mesh.num_vertices();
  GEOGRAD_CHECK(static_cast<int64_t>(curvatures.k1.size()) == reference.num_vertices(), reference.source,
                ": curvature alignment: curvatures of ", curvatures.k1.size(), " vertices for a mesh of ",
                reference.num_vertices());
  const std::vector<float> points(mesh.vertices.begin(), mesh.vertices.end());
  const cgal::ClosestFaces closest = cgal::closest_faces(reference, points);

  // Per vertex: the largest +e.d1 and -e.d1 over its edges (-2: no edge yet).
  std::vector<double> along(static_cast<size_t>(V), -2), against(static_cast<size_t>(V), -2);
  std::vector<int32_t> direction_of(static_cast<size_t>(V), -1);  // its reference vertex, or -1 (not counted)
  for (int64_t v = 0; v < V; ++v) {
    const int32_t* f = &reference.faces[3 * static_cast<size_t>(closest.face[v])];
    const int32_t r = *std::min_element(f, f + 3, [&](int32_t x, int32_t y) {
      return distance2(mesh.vertices, v, reference.vertices, x) < distance2(mesh.vertices, v, reference.vertices, y);
    });
    const double total = std::abs(curvatures.k1[r]) + std::abs(curvatures.k2[r]);
    if (total > 0 && std::abs(curvatures.k1[r] - curvatures.k2[r]) >= kMinAnisotropy * total) direction_of[v] = r;
  }
  auto visit = [&](int32_t from, int32_t to) {
    const int32_t r = direction_of[from];
    if (r < 0) return;
    double e[3], len = 0, dot = 0;
    for (int k = 0; k < 3; ++k) e[k] = mesh.vertices[3 * to + k] - mesh.vertices[3 * from + k], len += e[k] * e[k];
    if (!(len > 0)) return;
    for (int k = 0; k < 3; ++k) dot += e[k] * curvatures.d1[3 * r + k];
    dot /= std::sqrt(len);
    along[from] = std::max(along[from], dot), against[from] = std::max(against[from], -dot);
  };
  for (size_t f = 0; f < mesh.faces.size(); f += 3)
    for (int k = 0; k < 3; ++k) visit(mesh.faces[f + k], mesh.faces[f + (k + 1) % 3]), visit(mesh.faces[f + (k + 1) % 3], mesh.faces[f + k]);

  CurvatureAlignment out;
  for (int64_t v = 0; v < V; ++v) {
    if (direction_of[v] < 0 || along[v] < -1.5) continue;  // no direction, or no edge
    out.measure += 0.5 * (along[v] + against[v]);
    out.angle_deg += std::acos(std::clamp(std::max(along[v], against[v]), -1.0, 1.0)) * 180 / kPi;
    ++out.vertices;
  }
  if (out.vertices > 0) out.measure /= static_cast<double>(out.vertices), out.angle_deg /= static_cast<double>(out.vertices);
  return out;
}

}  // namespace geograd::recon
