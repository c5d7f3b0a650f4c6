#include "geograd/recon/curvature.h"

#include <CGAL/Monge_via_jet_fitting.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <cmath>

#include "geograd/core/error.h"

namespace geograd::recon {
namespace {
using Kernel = CGAL::Simple_cartesian<double>;
using Fitting = CGAL::Monge_via_jet_fitting<Kernel>;

Kernel::Vector_3 vec(const std::vector<double>& v, int64_t i) { return {v[3 * i], v[3 * i + 1], v[3 * i + 2]}; }
}  // namespace

PrincipalCurvatures principal_curvatures(const io::TriangleSoup& mesh, int32_t min_points, int32_t max_rings) {
  GEOGRAD_CHECK(min_points >= 6 && max_rings >= 1, "principal_curvatures: min_points ", min_points, " and max_rings ",
                max_rings, " (a degree-2 fit needs at least 6 points and 1 ring)");
  const int64_t V = mesh.num_vertices(), F = mesh.num_faces();
  for (int32_t i : mesh.faces)
    GEOGRAD_CHECK(i >= 0 && i < V, mesh.source, ": vertex index ", i, " out of range for ", V, " vertices");
  // Vertex neighbours (CSR) and area-weighted vertex normals from the faces.
  std::vector<int64_t> offsets(V + 1, 0);
  for (int32_t i : mesh.faces) offsets[i + 1] += 2;
  for (int64_t v = 0; v < V; ++v) offsets[v + 1] += offsets[v];
  std::vector<int32_t> nbr(offsets[V]);
  std::vector<int64_t> fill(offsets.begin(), offsets.end() - 1);
  std::vector<Kernel::Vector_3> normal(V, Kernel::Vector_3(0, 0, 0));
  for (int64_t f = 0; f < F; ++f) {
    const int32_t* c = &mesh.faces[3 * f];
    const Kernel::Vector_3 n =
        CGAL::cross_product(vec(mesh.vertices, c[1]) - vec(mesh.vertices, c[0]), vec(mesh.vertices, c[2]) - vec(mesh.vertices, c[0]));
    for (int k = 0; k < 3; ++k) {
      nbr[fill[c[k]]++] = c[(k + 1) % 3];
      nbr[fill[c[k]]++] = c[(k + 2) % 3];
      normal[c[k]] = normal[c[k]] + n;
    }
  }

  PrincipalCurvatures out;
  out.k1.assign(V, 0);
  out.k2.assign(V, 0);
  out.d1.assign(3 * V, 0);
  out.d2.assign(3 * V, 0);
  out.normal.assign(3 * V, 0);
  std::vector<int32_t> mark(V, -1), ring;
  std::vector<Kernel::Point_3> points;
  for (int64_t v = 0; v < V; ++v) {
    ring.assign(1, static_cast<int32_t>(v));
    mark[v] = static_cast<int32_t>(v);
    for (size_t begin = 0, rings = 0; ring.size() < static_cast<size_t>(min_points) && rings < static_cast<size_t>(max_rings);
         ++rings) {
      const size_t end = ring.size();
      for (size_t r = begin; r < end; ++r)
        for (int64_t p = offsets[ring[r]]; p < offsets[ring[r] + 1]; ++p)
          if (mark[nbr[p]] != v) mark[nbr[p]] = static_cast<int32_t>(v), ring.push_back(nbr[p]);
      if (ring.size() == end) break;
      begin = end;
    }
    const double length = std::sqrt(normal[v].squared_length());
    if (ring.size() < 6 || !(length > 0)) {
      out.unfitted.push_back(static_cast<int32_t>(v));
      continue;
    }
    points.clear();
    for (int32_t u : ring) points.emplace_back(mesh.vertices[3 * u], mesh.vertices[3 * u + 1], mesh.vertices[3 * u + 2]);
    Fitting fitting;
    Fitting::Monge_form monge = fitting(points.begin(), points.end(), 2, 2);
    monge.comply_wrt_given_normal(normal[v] / length);
    // CGAL's height function rises along the normal; ours bends away from it.
    const double k1 = -monge.principal_curvatures(1), k2 = -monge.principal_curvatures(0);
    const Kernel::Vector_3 n = monge.normal_direction(), d1 = monge.minimal_principal_direction();
    Kernel::Vector_3 d2 = monge.maximal_principal_direction();
    if (CGAL::cross_product(d1, d2) * n < 0) d2 = -d2;
    const double values[] = {k1, k2, n.x(), n.y(), n.z(), d1.x(), d1.y(), d1.z(), d2.x(), d2.y(), d2.z()};
    if (!std::all_of(std::begin(values), std::end(values), [](double x) { return std::isfinite(x); })) {
      out.unfitted.push_back(static_cast<int32_t>(v));
      continue;
    }
    out.k1[v] = k1;
    out.k2[v] = k2;
    for (int k = 0; k < 3; ++k) {
      out.normal[3 * v + k] = n[k];
      out.d1[3 * v + k] = d1[k];
      out.d2[3 * v + k] = d2[k];
    }
  }
  return out;
}

}  // namespace geograd::recon
