// recon::remesh_chart on charts with known answers: a flat square (UV = 3-D), a
// square rolled onto a quarter cylinder (UV an isometric unrolling), and the
// tiling check it relies on.
#include "geograd/recon/chart_remesh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "geograd/core/error.h"

namespace {

using namespace geograd;

// A side x side square split into 2 (cells^2) triangles, with its boundary sampled
// every `spacing` counter-clockwise; xyz from uv by `to3d`.
template <class F>
recon::ChartDomain square(double side, int cells, double spacing, F to3d) {
  recon::ChartDomain d;
  for (int r = 0; r <= cells; ++r)
    for (int q = 0; q <= cells; ++q) {
      const double u = side * q / cells, v = side * r / cells;
      d.uv.insert(d.uv.end(), {u, v});
      const auto x = to3d(u, v);
      d.xyz.insert(d.xyz.end(), x.begin(), x.end());
    }
  for (int r = 0; r < cells; ++r)
    for (int q = 0; q < cells; ++q) {
      const int a = r * (cells + 1) + q, b = a + 1, c = a + cells + 1, e = c + 1;
      d.faces.insert(d.faces.end(), {a, b, e, a, e, c});
    }
  const int per_side = static_cast<int>(std::round(side / spacing));
  const double corners[4][2] = {{0, 0}, {side, 0}, {side, side}, {0, side}};
  for (int s = 0; s < 4; ++s)
    for (int k = 0; k < per_side; ++k) {
      const double t = double(k) / per_side;
      const double u = corners[s][0] + t * (corners[(s + 1) % 4][0] - corners[s][0]);
      const double v = corners[s][1] + t * (corners[(s + 1) % 4][1] - corners[s][1]);
      d.boundary_uv.insert(d.boundary_uv.end(), {u, v});
      const auto x = to3d(u, v);
      d.boundary_xyz.insert(d.boundary_xyz.end(), x.begin(), x.end());
    }
  return d;
}

std::vector<double> angles_deg(const std::vector<double>& xyz, const std::vector<int32_t>& faces) {
  std::vector<double> out;
  for (size_t t = 0; t < faces.size(); t += 3)
    for (int k = 0; k < 3; ++k) {
      const int a = faces[t + k], b = faces[t + (k + 1) % 3], c = faces[t + (k + 2) % 3];
      double e1[3], e2[3], dot = 0, n1 = 0, n2 = 0;
      for (int i = 0; i < 3; ++i) {
        e1[i] = xyz[3 * b + i] - xyz[3 * a + i], e2[i] = xyz[3 * c + i] - xyz[3 * a + i];
        dot += e1[i] * e2[i], n1 += e1[i] * e1[i], n2 += e2[i] * e2[i];
      }
      out.push_back(std::acos(dot / std::sqrt(n1 * n2)) * 180 / M_PI);
    }
  return out;
}

double share_in_30_90(const std::vector<double>& angles) {
  double in = 0;
  for (double a : angles) in += a >= 30 && a <= 90;
  return in / angles.size();
}

TEST(ChartRemesh, FlatSquareTilesWithNearEquilateralTriangles) {
  const auto d = square(1.0, 4, 0.1, [](double u, double v) { return std::vector<double>{u, v, 0}; });
  recon::ChartRemeshOptions o;
  o.target_edge = 0.1, o.steps = 150;
  const recon::ChartRemeshResult r = recon::remesh_chart(d, o);
  const int64_t n = static_cast<int64_t>(r.uv.size() / 2);
  EXPECT_EQ(recon::check_tiling(r.uv, 40, r.faces), "");
  // An equilateral mesh of edge 0.1 over the unit square: ~115 vertices, ~230 faces.
  EXPECT_GT(n, 90);
  EXPECT_LT(n, 150);
  EXPECT_LT(r.final_loss, r.initial_loss);
  const std::vector<double> a = angles_deg(r.xyz, r.faces);
  EXPECT_GT(share_in_30_90(a), 0.9);
  std::printf("flat square: %lld vertices, %zu faces, angles in [30, 90]: %.3f, min %.1f deg, loss %.4f -> %.4f%s\n",
              static_cast<long long>(n), r.faces.size() / 3, share_in_30_90(a), *std::min_element(a.begin(), a.end()),
              r.initial_loss, r.final_loss, r.exact_fallback ? " (exact fallback)" : "");
}

TEST(ChartRemesh, CylinderChartLiesOnTheCylinder) {
  const double radius = 1;
  const auto d = square(M_PI / 2, 8, 0.1, [&](double u, double v) {
    return std::vector<double>{radius * std::cos(u / radius), radius * std::sin(u / radius), v};
  });
  recon::ChartRemeshOptions o;
  o.target_edge = 0.1, o.steps = 100;
  const recon::ChartRemeshResult r = recon::remesh_chart(d, o);
  EXPECT_EQ(recon::check_tiling(r.uv, static_cast<int64_t>(d.boundary_uv.size() / 2), r.faces), "");
  // Lifted through the piecewise-linear cylinder: within its chord error (8 cells per
  // quarter turn: 1 - cos(pi / 32) ~ 0.005).
  for (size_t i = 0; i < r.xyz.size(); i += 3)
    EXPECT_NEAR(std::hypot(r.xyz[i], r.xyz[i + 1]), radius, 0.006) << i / 3;
  EXPECT_GT(share_in_30_90(angles_deg(r.xyz, r.faces)), 0.85);
}

// A size field halving the edge length from the right side to the left: the density
// goes as 1 / scale^2, so the left half (mean scale 0.625) holds about twice the
// interior vertices of the right (0.875); triangles still well shaped.
TEST(ChartRemesh, EdgeScaleSetsTheLocalDensity) {
  const auto flat = [](double u, double v) { return std::vector<double>{u, v, 0}; };
  auto d = square(1.0, 4, 0.1, flat);
  for (size_t i = 0; i < d.uv.size() / 2; ++i) d.edge_scale.push_back(1 - 0.5 * (1 - d.uv[2 * i]));  // 0.5 at u = 0
  recon::ChartRemeshOptions o;
  o.target_edge = 0.2, o.steps = 150;
  const recon::ChartRemeshResult r = recon::remesh_chart(d, o);
  EXPECT_EQ(recon::check_tiling(r.uv, 40, r.faces), "");
  int64_t left = 0, right = 0;
  for (size_t i = 40; i < r.uv.size() / 2; ++i) (r.uv[2 * i] < 0.5 ? left : right) += 1;
  EXPECT_GT(left, 1.6 * right) << left << " " << right;
  EXPECT_GT(share_in_30_90(angles_deg(r.xyz, r.faces)), 0.8);

  d.edge_scale.pop_back();
  EXPECT_THROW(recon::remesh_chart(d, o), Error);
  d.edge_scale.push_back(0);
  EXPECT_THROW(recon::remesh_chart(d, o), Error);
}

TEST(ChartRemesh, CheckTilingFindsHolesFlipsAndMissingEdges) {
  const std::vector<double> uv{0, 0, 1, 0, 1, 1, 0, 1, 0.5, 0.5};
  EXPECT_EQ(recon::check_tiling(uv, 4, {0, 1, 4, 1, 2, 4, 2, 3, 4, 3, 0, 4}), "");
  EXPECT_NE(recon::check_tiling(uv, 4, {0, 1, 4, 1, 2, 4, 2, 3, 4}), "");             // a hole
  EXPECT_NE(recon::check_tiling(uv, 4, {0, 4, 1, 1, 2, 4, 2, 3, 4, 3, 0, 4}), "");    // a flipped face
  EXPECT_NE(recon::check_tiling(uv, 4, {0, 1, 2, 0, 2, 3, 0, 1, 4}), "");             // overlap
}

TEST(ChartRemesh, RefusesImpossibleDomains) {
  auto d = square(1.0, 2, 0.25, [](double u, double v) { return std::vector<double>{u, v, 0}; });
  recon::ChartRemeshOptions o;
  o.target_edge = 0;
  EXPECT_THROW(recon::remesh_chart(d, o), Error);
  o.target_edge = 0.25;
  auto clockwise = d;
  const size_t b = d.boundary_uv.size() / 2;
  for (size_t i = 0; i < b; ++i)  // the same samples, clockwise
    for (int k = 0; k < 2; ++k) clockwise.boundary_uv[2 * i + k] = d.boundary_uv[2 * (b - 1 - i) + k];
  EXPECT_THROW(recon::remesh_chart(clockwise, o), Error);
}

}  // namespace
