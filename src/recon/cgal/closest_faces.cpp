// Nearest surface points through CGAL's AABB tree (see cgal_recon.h).
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <cmath>

#include "cgal_recon.h"
#include "geograd/core/error.h"
#include "geograd/core/parallel.h"

namespace geograd::recon::cgal {

namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Triangles = std::vector<Kernel::Triangle_3>;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, Triangles::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

// The AABB tree over the mesh's faces of non-zero area, queried at the points (n x
// 3, float or double), in parallel.
template <typename Real>
ClosestFaces closest(const io::TriangleSoup& mesh, const std::vector<Real>& points) {
  auto vertex = [&](int32_t v) {
    return Kernel::Point_3(mesh.vertices[3 * v], mesh.vertices[3 * v + 1], mesh.vertices[3 * v + 2]);
  };
  Triangles triangles;
  std::vector<int32_t> face_of;  // the mesh face of each triangle
  for (int64_t f = 0; f < mesh.num_faces(); ++f) {
    Kernel::Triangle_3 t(vertex(mesh.faces[3 * f]), vertex(mesh.faces[3 * f + 1]), vertex(mesh.faces[3 * f + 2]));
    if (t.is_degenerate()) continue;  // a segment or a point: its neighbours cover it, if any
    triangles.push_back(t);
    face_of.push_back(static_cast<int32_t>(f));
  }
  GEOGRAD_CHECK(!triangles.empty(), mesh.source, ": no face of non-zero area to measure distances to");
  Tree tree(triangles.cbegin(), triangles.cend());
  tree.build();
  tree.accelerate_distance_queries();

  const int64_t n = static_cast<int64_t>(points.size() / 3);
  ClosestFaces out;
  out.distance.resize(static_cast<size_t>(n));
  out.face.resize(static_cast<size_t>(n));
  out.point.resize(3 * static_cast<size_t>(n));
  auto query = [&](int64_t i) {
    const Kernel::Point_3 q(points[3 * i], points[3 * i + 1], points[3 * i + 2]);
    const auto [closest, id] = tree.closest_point_and_primitive(q);
    out.distance[i] = std::sqrt(CGAL::squared_distance(q, closest));
    out.face[i] = face_of[static_cast<size_t>(id - triangles.cbegin())];
    for (int k = 0; k < 3; ++k) out.point[3 * i + k] = closest[k];
  };
  if (n > 0) query(0);  // builds whatever the tree still builds lazily, before threads share it
  parallel_for(n - 1, 1024, [&](int64_t begin, int64_t end) {
    for (int64_t i = begin; i < end; ++i) query(i + 1);
  });
  return out;
}

}  // namespace

ClosestFaces closest_faces(const io::TriangleSoup& mesh, const std::vector<float>& points) {
  return closest(mesh, points);
}

ClosestFaces closest_faces(const io::TriangleSoup& mesh, const std::vector<double>& points) {
  return closest(mesh, points);
}

}  // namespace geograd::recon::cgal
