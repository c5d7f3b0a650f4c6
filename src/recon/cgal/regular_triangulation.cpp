#include "geograd/recon/regular_triangulation.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_2.h>
#include <CGAL/Regular_triangulation_vertex_base_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <tuple>
#include <utility>

#include "geograd/core/error.h"

namespace geograd::recon {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase =
    CGAL::Triangulation_vertex_base_with_info_2<int32_t, Kernel, CGAL::Regular_triangulation_vertex_base_2<Kernel>>;
using FaceBase = CGAL::Regular_triangulation_face_base_2<Kernel>;
using Triangulation =
    CGAL::Regular_triangulation_2<Kernel, CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>>;

}  // namespace

RegularTriangulation regular_triangulation(const std::vector<double>& points, const std::vector<double>& weights) {
  const size_t n = weights.size();
  GEOGRAD_CHECK(points.size() == 2 * n, "regular_triangulation: ", points.size(), " coordinates for ", n,
                " weights (expected 2 per point)");
  GEOGRAD_CHECK(n <= static_cast<size_t>(std::numeric_limits<int32_t>::max()), "regular_triangulation: ", n,
                " points, more than int32 indices can address");
  for (size_t i = 0; i < n; ++i) {
    GEOGRAD_CHECK(std::isfinite(points[2 * i]) && std::isfinite(points[2 * i + 1]) && std::isfinite(weights[i]),
                  "regular_triangulation: point ", i, " is not finite (x ", points[2 * i], ", y ", points[2 * i + 1],
                  ", weight ", weights[i], ")");
  }

  // Of the points at one position CGAL keeps whichever it meets first; choosing the
  // heaviest (then the smallest index) here makes the result independent of that.
  std::vector<int32_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  auto key = [&](int32_t i) { return std::make_tuple(points[2 * i], points[2 * i + 1], -weights[i], i); };
  std::sort(order.begin(), order.end(), [&](int32_t a, int32_t b) { return key(a) < key(b); });

  RegularTriangulation out;
  std::vector<std::pair<Triangulation::Weighted_point, int32_t>> kept;
  kept.reserve(n);
  for (size_t k = 0; k < n; ++k) {
    const int32_t i = order[k];
    const double x = points[2 * i], y = points[2 * i + 1];
    if (k > 0 && x == points[2 * order[k - 1]] && y == points[2 * order[k - 1] + 1]) {
      out.hidden.push_back(i);
      continue;
    }
    kept.emplace_back(Triangulation::Weighted_point(Kernel::Point_2(x, y), weights[i]), i);
  }

  Triangulation triangulation;
  triangulation.insert(kept.begin(), kept.end());
  std::vector<char> is_vertex(n, 0);
  for (auto v = triangulation.finite_vertices_begin(); v != triangulation.finite_vertices_end(); ++v)
    is_vertex[v->info()] = 1;
  for (const auto& [point, i] : kept)
    if (!is_vertex[i]) out.hidden.push_back(i);
  std::sort(out.hidden.begin(), out.hidden.end());

  if (triangulation.dimension() < 2) return out;
  std::vector<std::array<int32_t, 3>> triangles;
  triangles.reserve(triangulation.number_of_faces());
  for (auto f : triangulation.finite_face_handles()) {
    std::array<int32_t, 3> t = {f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()};
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());  // keeps the orientation
    triangles.push_back(t);
  }
  std::sort(triangles.begin(), triangles.end());
  out.triangles.reserve(3 * triangles.size());
  for (const auto& t : triangles) out.triangles.insert(out.triangles.end(), t.begin(), t.end());
  return out;
}

}  // namespace geograd::recon
