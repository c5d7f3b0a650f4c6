// Area-weighted surface sampling (see points/surface_sample.h).
#include "geograd/points/surface_sample.h"

#include <algorithm>
#include <cmath>

#include "geograd/core/error.h"
#include "geograd/core/random.h"

namespace geograd::points {

namespace {

struct Vec3 {
  double x, y, z;
};
Vec3 sub(const Vec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Vec3 cross(const Vec3& a, const Vec3& b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
double norm(const Vec3& a) { return std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z); }

}  // namespace

SurfaceSample sample_surface(const std::vector<double>& vertices, const std::vector<int32_t>& faces, int64_t n,
                             uint64_t seed) {
  GEOGRAD_CHECK(n >= 1, "sample_surface: n = ", n, " points asked, need at least 1");
  GEOGRAD_CHECK(vertices.size() % 3 == 0 && faces.size() % 3 == 0, "sample_surface: vertices (", vertices.size(),
                " values) and faces (", faces.size(), " values) must be V x 3 and F x 3");
  const int64_t V = static_cast<int64_t>(vertices.size() / 3), F = static_cast<int64_t>(faces.size() / 3);
  GEOGRAD_CHECK(F > 0, "sample_surface: the mesh has no faces");
  for (const double v : vertices) GEOGRAD_CHECK(std::isfinite(v), "sample_surface: a vertex is NaN or infinite");
  auto vertex = [&](int32_t i) { return Vec3{vertices[3 * i], vertices[3 * i + 1], vertices[3 * i + 2]}; };
  std::vector<double> cumulative(static_cast<size_t>(F));
  std::vector<Vec3> unit_normal(static_cast<size_t>(F));
  double total = 0;
  for (int64_t f = 0; f < F; ++f) {
    for (int c = 0; c < 3; ++c)
      GEOGRAD_CHECK(faces[3 * f + c] >= 0 && faces[3 * f + c] < V, "sample_surface: face ", f, " has vertex index ",
                    faces[3 * f + c], ", out of range (", V, " vertices)");
    const Vec3 a = vertex(faces[3 * f]);
    const Vec3 nrm = cross(sub(vertex(faces[3 * f + 1]), a), sub(vertex(faces[3 * f + 2]), a));
    const double twice_area = norm(nrm);
    unit_normal[f] = twice_area > 0 ? Vec3{nrm.x / twice_area, nrm.y / twice_area, nrm.z / twice_area} : Vec3{0, 0, 0};
    total += 0.5 * twice_area;
    cumulative[f] = total;
  }
  GEOGRAD_CHECK(total > 0, "sample_surface: the mesh has zero total area (", F, " degenerate faces)");

  SurfaceSample s;
  s.points.resize(3 * static_cast<size_t>(n));
  s.normals.resize(3 * static_cast<size_t>(n));
  s.face.resize(static_cast<size_t>(n));
  Rng rng(seed);
  for (int64_t i = 0; i < n; ++i) {
    // The first face whose cumulative area exceeds u: zero-area faces are never drawn.
    const double u = rng.uniform() * total;
    const int64_t f = std::min<int64_t>(F - 1, std::upper_bound(cumulative.begin(), cumulative.end(), u) - cumulative.begin());
    const double r1 = std::sqrt(rng.uniform()), r2 = rng.uniform();
    const double wa = 1 - r1, wb = r1 * (1 - r2), wc = r1 * r2;
    const Vec3 a = vertex(faces[3 * f]), b = vertex(faces[3 * f + 1]), c = vertex(faces[3 * f + 2]);
    s.points[3 * i] = static_cast<float>(wa * a.x + wb * b.x + wc * c.x);
    s.points[3 * i + 1] = static_cast<float>(wa * a.y + wb * b.y + wc * c.y);
    s.points[3 * i + 2] = static_cast<float>(wa * a.z + wb * b.z + wc * c.z);
    s.normals[3 * i] = static_cast<float>(unit_normal[f].x);
    s.normals[3 * i + 1] = static_cast<float>(unit_normal[f].y);
    s.normals[3 * i + 2] = static_cast<float>(unit_normal[f].z);
    s.face[i] = static_cast<int32_t>(f);
  }
  return s;
}

}  // namespace geograd::points
