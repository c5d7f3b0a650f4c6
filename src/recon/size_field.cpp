#include "geograd/recon/size_field.h"

#include <algorithm>
#include <cmath>

#include "geograd/core/error.h"

namespace geograd::recon {
namespace {

constexpr double kMinArea = 5e-5, kAreaRange = 1e-3;  // the method's target area at kappa 1 and its rise to kappa 0
// Rounds of averaging kappa over each vertex and its neighbours. Jet-fitted
// curvature changes from vertex to vertex (and jumps at sharp edges); followed as
// it is, the edge length does too, and the triangles between sizes are poor: on
// spot at 2,000 vertices 10 rounds raise the share of angles in [30, 90] from 0.85
// to 0.93 and lower the Chamfer distance by a fifth; on fandisk they keep the
// vertex budget (1,454 vertices without, 1,939 with).
constexpr int kSmoothingRounds = 10;

double face_area(const std::vector<double>& x, const int32_t* f) {
  double e1[3], e2[3];
  for (int k = 0; k < 3; ++k) e1[k] = x[3 * f[1] + k] - x[3 * f[0] + k], e2[k] = x[3 * f[2] + k] - x[3 * f[0] + k];
  return 0.5 * std::hypot(e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]);
}

double quantile(std::vector<double> v, double q) {
  const size_t k = static_cast<size_t>(q * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

}  // namespace

std::vector<double> curvature_edge_scale(const io::TriangleSoup& mesh, const PrincipalCurvatures& curvatures) {
  const int64_t V = mesh.num_vertices();
  GEOGRAD_CHECK(static_cast<int64_t>(curvatures.k1.size()) == V && static_cast<int64_t>(curvatures.k2.size()) == V,
                mesh.source, ": size field: curvatures of ", curvatures.k1.size(), " vertices for a mesh of ", V);
  std::vector<double> vertex_area(static_cast<size_t>(V), 0.0);
  for (int64_t f = 0; f < mesh.num_faces(); ++f) {
    const double a = face_area(mesh.vertices, &mesh.faces[3 * f]);
    for (int k = 0; k < 3; ++k) vertex_area[mesh.faces[3 * f + k]] += a / 3;
  }
  std::vector<char> fitted(static_cast<size_t>(V), 1);
  for (int32_t v : curvatures.unfitted) fitted[v] = 0;
  std::vector<double> c(static_cast<size_t>(V), 0.0), measured;
  for (int64_t v = 0; v < V; ++v)
    if (fitted[v] && vertex_area[v] > 0) {
      c[v] = std::abs(curvatures.k1[v]) + std::abs(curvatures.k2[v]);
      measured.push_back(c[v]);
    }
  if (measured.empty()) return std::vector<double>(static_cast<size_t>(V), 1.0);  // nothing bends, as far as is known
  const double lo = quantile(measured, 0.1), hi = quantile(measured, 0.9);
  // The spread curvature is normalised by is at least half the 90% quantile and
  // 1 / sqrt(area) (a floor at the mesh's own scale): a surface whose curvature
  // barely varies (a sphere, a plane, up to the noise of the fit) is not stretched
  // over the whole range of sizes.
  double area = 0;
  for (double a : vertex_area) area += a;
  GEOGRAD_CHECK(area > 0, mesh.source, ": size field: the mesh has no area");
  const double spread = std::max({hi - lo, hi / 2, 1 / std::sqrt(area)});

  std::vector<double> kappa(static_cast<size_t>(V));
  for (int64_t v = 0; v < V; ++v) kappa[v] = fitted[v] ? std::clamp((c[v] - lo) / spread, 0.0, 1.0) : 0.0;
  for (int round = 0; round < kSmoothingRounds; ++round) {
    std::vector<double> sum(kappa), count(static_cast<size_t>(V), 1.0);
    for (int64_t f = 0; f < mesh.num_faces(); ++f)
      for (int k = 0; k < 3; ++k) {
        const int32_t a = mesh.faces[3 * f + k], b = mesh.faces[3 * f + (k + 1) % 3];
        sum[a] += kappa[b], count[a] += 1, sum[b] += kappa[a], count[b] += 1;
      }
    for (int64_t v = 0; v < V; ++v) kappa[v] = sum[v] / count[v];
  }
  std::vector<double> scale(static_cast<size_t>(V));
  double inverse = 0;  // sum of area / scale^2
  for (int64_t v = 0; v < V; ++v) {
    scale[v] = std::sqrt(kMinArea + kAreaRange * (1 - kappa[v]));
    inverse += vertex_area[v] / (scale[v] * scale[v]);
  }
  const double norm = std::sqrt(inverse / area);
  for (double& s : scale) s *= norm;
  return scale;
}

}  // namespace geograd::recon
