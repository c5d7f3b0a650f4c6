// recon::make_charts on real meshes and made-up ones: every face in exactly one
// chart or failed entry, every chart a disc with one boundary loop, no flipped UV
// triangle, UV lengths at 3-D scale, distortion within the bounds; a plane is one
// undistorted chart, a sphere needs several; bad input fails only its own faces.
#include "geograd/recon/charts.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "geograd/core/error.h"
#include "geograd/io/mesh_io.h"
#include "recon/test_meshes.h"

namespace {

using namespace geograd;
using geograd::testing::open_grid;
using geograd::testing::icosphere;

double length3(const io::TriangleSoup& m, int32_t a, int32_t b) {
  return std::sqrt(std::pow(m.vertices[3 * a] - m.vertices[3 * b], 2) +
                   std::pow(m.vertices[3 * a + 1] - m.vertices[3 * b + 1], 2) +
                   std::pow(m.vertices[3 * a + 2] - m.vertices[3 * b + 2], 2));
}

struct EdgeStats {
  double median_log_ratio = 0, max_log_ratio = 0;
};

// Checks every invariant of the result and returns |log(UV / 3-D)| edge-length stats.
EdgeStats check_charts(const io::TriangleSoup& mesh, const recon::Charts& r, const recon::ChartOptions& options) {
  std::vector<int> owner(mesh.num_faces(), 0);
  for (const recon::Chart& c : r.charts)
    for (int32_t f : c.faces) ++owner[f];
  for (const recon::FailedChart& c : r.failed) {
    EXPECT_FALSE(c.reason.empty());
    for (int32_t f : c.faces) ++owner[f];
  }
  for (int64_t f = 0; f < mesh.num_faces(); ++f) EXPECT_EQ(owner[f], 1) << "face " << f;
  EXPECT_EQ(static_cast<int64_t>(r.face_chart.size()), mesh.num_faces());
  std::vector<double> ratios;
  for (size_t ci = 0; ci < r.charts.size(); ++ci) {
    const recon::Chart& c = r.charts[ci];
    const int64_t V = static_cast<int64_t>(c.vertices.size()), F = static_cast<int64_t>(c.faces.size());
    EXPECT_EQ(c.triangles.size(), 3 * c.faces.size());
    EXPECT_EQ(c.uv.size(), 2 * c.vertices.size());
    if (c.triangles.size() != 3 * c.faces.size() || c.uv.size() != 2 * c.vertices.size()) continue;
    EXPECT_LE(V, options.max_chart_vertices);
    std::map<std::pair<int32_t, int32_t>, int> directed;
    for (int64_t t = 0; t < F; ++t) {
      EXPECT_EQ(r.face_chart[c.faces[t]], static_cast<int32_t>(ci));
      const int32_t* k = &c.triangles[3 * t];
      for (int e = 0; e < 3; ++e) {
        EXPECT_EQ(c.vertices[k[e]], mesh.faces[3 * c.faces[t] + e]);
        ++directed[{k[e], k[(e + 1) % 3]}];
      }
      const double* a = &c.uv[2 * k[0]];
      const double* b = &c.uv[2 * k[1]];
      const double* d = &c.uv[2 * k[2]];
      EXPECT_GT((b[0] - a[0]) * (d[1] - a[1]) - (b[1] - a[1]) * (d[0] - a[0]), 0) << "chart " << ci << " face " << t;
    }
    int64_t boundary_edges = 0;
    std::set<std::pair<int32_t, int32_t>> boundary;
    for (const auto& [e, n] : directed) {
      EXPECT_EQ(n, 1);
      if (!directed.count({e.second, e.first})) ++boundary_edges, boundary.insert(e);
    }
    const int64_t E = (static_cast<int64_t>(directed.size()) + boundary_edges) / 2;
    EXPECT_EQ(V - E + F, 1) << "chart " << ci;
    // One loop: the chart's boundary walks every boundary edge once.
    EXPECT_EQ(static_cast<int64_t>(c.boundary.size()), boundary_edges) << "chart " << ci;
    for (size_t i = 0; i < c.boundary.size(); ++i)
      EXPECT_TRUE(boundary.count({c.boundary[i], c.boundary[(i + 1) % c.boundary.size()]})) << "chart " << ci;
    EXPECT_LE(c.distortion.max_angle, options.max_angle_distortion);
    EXPECT_LE(c.distortion.max_area, options.max_area_distortion);
    EXPECT_LE(c.distortion.mean_angle, c.distortion.max_angle);
    for (const auto& [e, n] : directed) {
      const double uv = std::hypot(c.uv[2 * e.first] - c.uv[2 * e.second], c.uv[2 * e.first + 1] - c.uv[2 * e.second + 1]);
      ratios.push_back(std::abs(std::log(uv / length3(mesh, c.vertices[e.first], c.vertices[e.second]))));
    }
  }
  EdgeStats s;
  if (ratios.empty()) return s;
  std::sort(ratios.begin(), ratios.end());
  s.median_log_ratio = ratios[ratios.size() / 2];
  s.max_log_ratio = ratios.back();
  return s;
}

class RealMesh : public ::testing::TestWithParam<std::string> {};

TEST_P(RealMesh, EveryFaceInOneDiscChartAtThreeDScale) {
  const io::TriangleSoup mesh = io::read_mesh(std::string(GEOGRAD_SHARED_DATA) + "/" + GetParam());
  const recon::ChartOptions options;
  const recon::Charts r = recon::make_charts(mesh, options);
  EXPECT_GE(r.charts.size(), 2u);
  EXPECT_TRUE(r.failed.empty()) << r.failed.front().reason;
  const EdgeStats s = check_charts(mesh, r, options);
  // Conformal maps at matched area keep edge lengths: typically within a few %,
  // and never beyond what the bounds allow (s2 <= length ratio <= s1 with s1 / s2 <=
  // 1 + a and s1 s2 within e^(+-A): |log ratio| <= (log(1 + a) + A) / 2).
  EXPECT_LT(s.median_log_ratio, 0.1);
  EXPECT_LE(s.max_log_ratio, 0.5 * (std::log1p(options.max_angle_distortion) + options.max_area_distortion) + 1e-9);
  RecordProperty("median_abs_log_edge_ratio", std::to_string(s.median_log_ratio));
  RecordProperty("max_abs_log_edge_ratio", std::to_string(s.max_log_ratio));
  std::printf("%s: %zu charts, |log(uv/3d edge)| median %.4f max %.4f\n", GetParam().c_str(), r.charts.size(),
              s.median_log_ratio, s.max_log_ratio);
}

INSTANTIATE_TEST_SUITE_P(Charts, RealMesh,
                         ::testing::Values("libigl-tutorial-data/fandisk.off", "libigl-tutorial-data/bunny.off",
                                           "common-3d-test-models/data/spot.obj"),
                         [](const auto& info) {
                           const std::string& p = info.param;
                           return p.substr(p.rfind('/') + 1, p.rfind('.') - p.rfind('/') - 1);
                         });

TEST(Charts, APlaneIsOneChartWithoutDistortion) {
  const io::TriangleSoup mesh = open_grid(20, 3.0);
  const recon::Charts r = recon::make_charts(mesh);
  ASSERT_EQ(r.charts.size(), 1u);
  EXPECT_TRUE(r.failed.empty());
  const recon::Chart& c = r.charts[0];
  EXPECT_LT(c.distortion.max_angle, 1e-9);
  EXPECT_LT(c.distortion.max_area, 1e-9);
  EXPECT_EQ(c.boundary.size(), 80u);
  const EdgeStats s = check_charts(mesh, r, recon::ChartOptions{});
  EXPECT_LT(s.max_log_ratio, 1e-9);
}

TEST(Charts, AClosedSphereNeedsSeveralDiscs) {
  const io::TriangleSoup mesh = icosphere(3, 1.0);
  recon::ChartOptions options;
  options.target_charts = 1;  // one proxy cannot be a disc: the pieces must split
  const recon::Charts r = recon::make_charts(mesh, options);
  EXPECT_GE(r.charts.size(), 2u);
  EXPECT_TRUE(r.failed.empty());
  check_charts(mesh, r, options);
}

TEST(Charts, BadFacesFailAloneAndTheRestIsCharted) {
  io::TriangleSoup mesh = open_grid(6);
  const int32_t V = static_cast<int32_t>(mesh.num_vertices());
  mesh.faces.insert(mesh.faces.end(), {0, 0, 1});  // a repeated vertex
  mesh.vertices.insert(mesh.vertices.end(), {0.5, 0.5, 1.0, 2.0, 2.0, 0.0, 3.0, 2.0, 0.0, 4.0, 2.0, 0.0});
  mesh.faces.insert(mesh.faces.end(), {0, 8, V});          // a third face on edge (0, 8)
  mesh.faces.insert(mesh.faces.end(), {V + 1, V + 2, V + 3});  // zero area (collinear)
  const recon::Charts r = recon::make_charts(mesh);
  ASSERT_EQ(r.charts.size(), 1u);
  EXPECT_EQ(r.charts[0].faces.size(), 72u);
  std::vector<int32_t> failed;
  std::string reasons;
  for (const recon::FailedChart& f : r.failed) {
    failed.insert(failed.end(), f.faces.begin(), f.faces.end());
    reasons += f.reason + "; ";
  }
  std::sort(failed.begin(), failed.end());
  EXPECT_EQ(failed, (std::vector<int32_t>{72, 73, 74}));
  EXPECT_NE(reasons.find("degenerate"), std::string::npos) << reasons;
  EXPECT_NE(reasons.find("non-manifold"), std::string::npos) << reasons;
  check_charts(mesh, r, recon::ChartOptions{});
}

TEST(Charts, SeveralComponentsAndTinyMeshes) {
  io::TriangleSoup mesh = open_grid(4);
  const io::TriangleSoup other = open_grid(3);
  const int32_t offset = static_cast<int32_t>(mesh.num_vertices());
  for (size_t i = 0; i < other.vertices.size(); i += 3)
    mesh.vertices.insert(mesh.vertices.end(), {other.vertices[i] + 5, other.vertices[i + 1], 1.0});
  for (int32_t i : other.faces) mesh.faces.push_back(i + offset);
  recon::ChartOptions options;
  options.target_charts = 1;
  const recon::Charts r = recon::make_charts(mesh, options);
  EXPECT_EQ(r.charts.size(), 2u);
  check_charts(mesh, r, options);

  io::TriangleSoup triangle;
  triangle.vertices = {0, 0, 0, 1, 0, 0, 0, 2, 0};
  triangle.faces = {0, 1, 2};
  const recon::Charts one = recon::make_charts(triangle);
  ASSERT_EQ(one.charts.size(), 1u);
  EXPECT_LT(one.charts[0].distortion.max_angle, 1e-12);
  EXPECT_TRUE(recon::make_charts(io::TriangleSoup{}).charts.empty());
}

TEST(Charts, OptionsOutOfRangeAreRefused) {
  recon::ChartOptions options;
  options.max_chart_vertices = 2;
  EXPECT_THROW(recon::make_charts(open_grid(2), options), Error);
}

}  // namespace
