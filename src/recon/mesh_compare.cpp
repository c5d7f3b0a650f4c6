// Sampled distances between two surfaces (see recon/mesh_compare.h).
#include "geograd/recon/mesh_compare.h"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "cgal/cgal_recon.h"
#include "geograd/core/error.h"
#include "geograd/points/surface_sample.h"

namespace geograd::recon {

namespace {

// One direction: from samples of `from` to the surface `to`.
struct OneWay {
  double mean = 0, mean_square = 0, max = 0, normal_dot = 0, within = 0;
};

Eigen::Vector3d unit_normal(const io::TriangleSoup& m, int32_t f) {
  auto p = [&](int k) {
    const int32_t v = m.faces[3 * f + k];
    return Eigen::Vector3d(m.vertices[3 * v], m.vertices[3 * v + 1], m.vertices[3 * v + 2]);
  };
  return (p(1) - p(0)).cross(p(2) - p(0)).normalized();
}

OneWay one_way(const io::TriangleSoup& from, const io::TriangleSoup& to, int64_t samples, uint64_t seed,
               double threshold) {
  const points::SurfaceSample s = points::sample_surface(from.vertices, from.faces, samples, seed);
  const cgal::ClosestFaces c = cgal::closest_faces(to, s.points);
  OneWay w;
  for (int64_t i = 0; i < samples; ++i) {
    const double d = c.distance[i];
    const Eigen::Vector3d n(s.normals[3 * i], s.normals[3 * i + 1], s.normals[3 * i + 2]);
    w.mean += d;
    w.mean_square += d * d;
    w.max = std::max(w.max, d);
    w.normal_dot += std::abs(n.dot(unit_normal(to, c.face[i])));
    w.within += d <= threshold;
  }
  const double n = static_cast<double>(samples);
  w.mean /= n;
  w.mean_square /= n;
  w.normal_dot /= n;
  w.within /= n;
  return w;
}

}  // namespace

MeshComparison compare_meshes(const io::TriangleSoup& a, const io::TriangleSoup& b, const CompareOptions& options) {
  GEOGRAD_CHECK(options.samples >= 1, "compare: ", options.samples, " samples per surface (need at least 1)");
  GEOGRAD_CHECK(std::isfinite(options.threshold) && options.threshold >= 0, "compare: threshold ", options.threshold,
                " is not a distance (give one above 0, or 0 for 1% of A's bounding-box diagonal)");
  MeshComparison r;
  r.a = mesh_quality(a);
  r.b = mesh_quality(b);
  auto check_area = [](const io::TriangleSoup& m, const MeshQuality& q) {
    GEOGRAD_CHECK(q.faces > q.degenerate_faces, m.source, ": no face of non-zero area to sample (", q.faces,
                  " faces, all degenerate)");
  };
  check_area(a, r.a);
  check_area(b, r.b);
  r.samples = options.samples;
  r.threshold = options.threshold > 0 ? options.threshold : 0.01 * bbox_diagonal(a);
  const OneWay ab = one_way(a, b, options.samples, options.seed, r.threshold);
  const OneWay ba = one_way(b, a, options.samples, options.seed + 1, r.threshold);
  r.chamfer_l1 = 0.5 * (ab.mean + ba.mean);
  r.chamfer_l2 = 0.5 * (ab.mean_square + ba.mean_square);
  r.hausdorff = std::max(ab.max, ba.max);
  r.normal_consistency = 0.5 * (ab.normal_dot + ba.normal_dot);
  r.precision = ba.within;
  r.recall = ab.within;
  r.fscore = r.precision + r.recall > 0 ? 2 * r.precision * r.recall / (r.precision + r.recall) : 0;
  const PrincipalCurvatures curvatures = principal_curvatures(a);
  r.alignment_a = curvature_alignment(a, a, curvatures);
  r.alignment_b = curvature_alignment(b, a, curvatures);
  return r;
}

}  // namespace geograd::recon
