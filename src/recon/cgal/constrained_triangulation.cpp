#include "geograd/recon/constrained_triangulation.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <cmath>
#include <queue>

#include "geograd/core/error.h"

namespace geograd::recon {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<int32_t, Kernel>;
// Each face's info: how many polygon sides separate it from the unbounded face.
using FaceBase = CGAL::Constrained_triangulation_face_base_2<
    Kernel, CGAL::Triangulation_face_base_with_info_2<int, Kernel>>;
using Triangulation = CGAL::Constrained_Delaunay_triangulation_2<
    Kernel, CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>, CGAL::Exact_predicates_tag>;

// Nesting depth of every face: flood fill from the infinite face, one more across a
// constrained edge (CGAL's polygon-domain idiom).
void mark_depths(Triangulation& t) {
  for (auto f = t.all_faces_begin(); f != t.all_faces_end(); ++f) f->info() = -1;
  std::queue<std::pair<Triangulation::Face_handle, int>> pending;
  pending.push({t.infinite_face(), 0});
  std::queue<Triangulation::Face_handle> across;
  while (!pending.empty()) {
    auto [start, depth] = pending.front();
    pending.pop();
    if (start->info() != -1) continue;
    std::queue<Triangulation::Face_handle> flood;
    flood.push(start);
    start->info() = depth;
    while (!flood.empty()) {
      const Triangulation::Face_handle f = flood.front();
      flood.pop();
      for (int i = 0; i < 3; ++i) {
        const Triangulation::Face_handle g = f->neighbor(i);
        if (g->info() != -1) continue;
        if (t.is_constrained({f, i})) {
          pending.push({g, depth + 1});
        } else {
          g->info() = depth;
          flood.push(g);
        }
      }
    }
  }
}

}  // namespace

std::vector<int32_t> constrained_delaunay(const std::vector<double>& points, int64_t b) {
  const int64_t n = static_cast<int64_t>(points.size() / 2);
  GEOGRAD_CHECK(points.size() % 2 == 0 && b >= 3 && b <= n, "constrained_delaunay: ", points.size(),
                " coordinates with a polygon of ", b, " (need n x 2 and 3 <= b <= n)");
  for (double x : points) GEOGRAD_CHECK(std::isfinite(x), "constrained_delaunay: a coordinate is not finite");
  Triangulation t;
  std::vector<Triangulation::Vertex_handle> handle(static_cast<size_t>(n));
  for (int64_t i = 0; i < n; ++i) {
    const size_t before = t.number_of_vertices();
    handle[i] = t.insert(Kernel::Point_2(points[2 * i], points[2 * i + 1]));
    if (t.number_of_vertices() > before) handle[i]->info() = static_cast<int32_t>(i);  // else: the first point there
  }
  const size_t vertices = t.number_of_vertices();
  for (int64_t i = 0; i < b; ++i) t.insert_constraint(handle[i], handle[(i + 1) % b]);
  // Crossing sides would meet at a new vertex, which no input point stands for.
  GEOGRAD_CHECK(t.number_of_vertices() == vertices, "constrained_delaunay: the polygon crosses itself");
  mark_depths(t);
  std::vector<int32_t> out;
  for (auto f = t.finite_faces_begin(); f != t.finite_faces_end(); ++f)
    if (f->info() % 2 == 1)
      for (int k = 0; k < 3; ++k) out.push_back(f->vertex(k)->info());
  return out;
}

}  // namespace geograd::recon
