// MeshCNN's 5 edge features in parity (epsilon 0.1) and exact mode; the
// formulas are listed in geograd/mesh/edge_features.h.
#include "geograd/mesh/edge_features.h"

#include <algorithm>
#include <cmath>

#include "geograd/core/error.h"

namespace geograd::mesh {

namespace {

constexpr double kPi = 3.14159265358979323846;

struct V3 {
  double x, y, z;
};
V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V3 operator*(double s, V3 a) { return {s * a.x, s * a.y, s * a.z}; }
double dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
V3 cross(V3 a, V3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
double norm(V3 a) { return std::sqrt(dot(a, a)); }

// u / (|u| + eps) in parity mode; u / |u| (zero stays zero) in exact mode.
V3 unit(V3 u, FeatureMode mode) {
  const double n = norm(u);
  if (mode == FeatureMode::Parity) return (1.0 / (n + kParityEpsilon)) * u;
  return n > 0 ? (1.0 / n) * u : u;
}

double safe_acos(double c) { return std::acos(std::clamp(c, -1.0, 1.0)); }

// The angle at apex o facing the edge (a, b).
double opposite_angle(V3 a, V3 b, V3 o, FeatureMode mode) { return safe_acos(dot(unit(a - o, mode), unit(b - o, mode))); }

// Distance of o from the line a->b, over |b - a|.
double height_ratio(V3 a, V3 b, V3 o, FeatureMode mode) {
  const V3 ab = b - a;
  const double len = norm(ab);
  if (mode == FeatureMode::Parity) {
    const double t = dot(ab, o - a) / (len + kParityEpsilon);
    const V3 foot = a + (t / len) * ab;
    return norm(o - foot) / len;
  }
  return len > 0 ? norm(cross(ab, o - a)) / (len * len) : 0.0;
}

struct EdgeCorners {
  V3 v0, v1, v2, v3;
};

EdgeCorners corners(const EdgeMesh& m, const int32_t* p) {
  auto at = [&m](int32_t v) { return V3{m.vertices[3 * v], m.vertices[3 * v + 1], m.vertices[3 * v + 2]}; };
  return {at(p[0]), at(p[1]), at(p[2]), at(p[3])};
}

double dihedral(const EdgeCorners& c, FeatureMode mode) {
  const V3 n1 = unit(cross(c.v2 - c.v0, c.v1 - c.v0), mode);
  const V3 n2 = unit(cross(c.v3 - c.v1, c.v0 - c.v1), mode);
  return kPi - safe_acos(dot(n1, n2));
}

void check_points(const EdgeMesh& m, const std::vector<int32_t>& points) {
  GEOGRAD_CHECK_SHAPE(static_cast<int64_t>(points.size()) == 4 * m.num_edges(), m.source, ": edge features need ",
                      m.num_edges(), " x 4 edge points, got ", points.size(), " values");
}

}  // namespace

const char* feature_mode_name(FeatureMode mode) { return mode == FeatureMode::Parity ? "parity" : "exact"; }

FeatureMode parse_feature_mode(const std::string& name) {
  if (name == "parity") return FeatureMode::Parity;
  if (name == "exact") return FeatureMode::Exact;
  GEOGRAD_CHECK(false, "unknown edge feature mode '", name, "' (expected 'parity' or 'exact')");
  return FeatureMode::Parity;
}

std::vector<double> dihedral_angles(const EdgeMesh& m, const std::vector<int32_t>& points, FeatureMode mode) {
  check_points(m, points);
  std::vector<double> out(static_cast<size_t>(m.num_edges()));
  for (int64_t e = 0; e < m.num_edges(); ++e) out[e] = dihedral(corners(m, &points[4 * e]), mode);
  return out;
}

std::vector<double> edge_angles_and_ratios(const EdgeMesh& m, const std::vector<int32_t>& points, FeatureMode mode) {
  check_points(m, points);
  std::vector<double> out(static_cast<size_t>(kEdgeFeatureChannels * m.num_edges()));
  for (int64_t e = 0; e < m.num_edges(); ++e) {
    const EdgeCorners c = corners(m, &points[4 * e]);
    const double a1 = opposite_angle(c.v0, c.v1, c.v2, mode), a2 = opposite_angle(c.v1, c.v0, c.v3, mode);
    const double r1 = height_ratio(c.v0, c.v1, c.v2, mode), r2 = height_ratio(c.v1, c.v0, c.v3, mode);
    double* f = &out[kEdgeFeatureChannels * e];
    f[0] = dihedral(c, mode);
    f[1] = std::min(a1, a2);
    f[2] = std::max(a1, a2);
    f[3] = std::min(r1, r2);
    f[4] = std::max(r1, r2);
  }
  return out;
}

}  // namespace geograd::mesh
