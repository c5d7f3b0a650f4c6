// Locating UV points in a chart and lifting them to 3-D: a chart vertex's UV lifts
// exactly to its position, inner points land on their 3-D triangle, points outside
// the chart get the nearest triangle with clamped coordinates.
#include "geograd/recon/lift.h"

#include <gtest/gtest.h>

#include <cmath>

#include "geograd/core/error.h"
#include "geograd/core/random.h"
#include "geograd/io/mesh_io.h"
#include "geograd/recon/charts.h"
#include "geograd/recon/uv_locate.h"

namespace {

using namespace geograd;

class LiftOnSpot : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    mesh_ = new io::TriangleSoup(io::read_mesh(std::string(GEOGRAD_SHARED_DATA) + "/common-3d-test-models/data/spot.obj"));
    charts_ = new recon::Charts(recon::make_charts(*mesh_));
  }
  static void TearDownTestSuite() {
    delete charts_;
    delete mesh_;
  }
  // The chart's 3-D positions as a (V, 3) tensor.
  static Tensor positions(const recon::Chart& c) {
    std::vector<double> p;
    for (int32_t v : c.vertices) p.insert(p.end(), &mesh_->vertices[3 * v], &mesh_->vertices[3 * v] + 3);
    return Tensor::from_vector(p, Shape{static_cast<int64_t>(c.vertices.size()), 3});
  }
  static Tensor lift(const recon::Chart& c, const std::vector<double>& points, const recon::UvLocation& at) {
    const int64_t n = static_cast<int64_t>(points.size() / 2);
    return recon::lift(Tensor::from_vector(points, Shape{n, 2}), positions(c),
                       Tensor::from_vector(c.uv, Shape{static_cast<int64_t>(c.vertices.size()), 2}),
                       Tensor::from_vector(c.triangles, Shape{static_cast<int64_t>(c.faces.size()), 3}),
                       Tensor::from_vector(at.face, Shape{n}));
  }
  static io::TriangleSoup* mesh_;
  static recon::Charts* charts_;
};
io::TriangleSoup* LiftOnSpot::mesh_ = nullptr;
recon::Charts* LiftOnSpot::charts_ = nullptr;

TEST_F(LiftOnSpot, AChartVertexLiftsToItsOwnPosition) {
  ASSERT_FALSE(charts_->charts.empty());
  for (const recon::Chart& c : charts_->charts) {
    const recon::UvLocation at = recon::UvLocator(c.uv, c.triangles).locate(c.uv);
    const Tensor out = lift(c, c.uv, at);
    for (size_t v = 0; v < c.vertices.size(); ++v) {
      EXPECT_TRUE(at.inside[v]);
      for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(out.data<double>()[3 * v + k], mesh_->vertices[3 * c.vertices[v] + k], 1e-12);
    }
  }
}

TEST_F(LiftOnSpot, InnerPointsLandOnTheirTriangle) {
  const recon::Chart& c = charts_->charts.front();
  Rng rng(7);
  std::vector<double> points, expected;
  std::vector<int32_t> faces;
  for (size_t t = 0; t < c.faces.size(); t += 3) {
    double w[3] = {rng.uniform(0.05, 1), rng.uniform(0.05, 1), rng.uniform(0.05, 1)};
    const double s = w[0] + w[1] + w[2];
    double u = 0, v = 0, p[3] = {0, 0, 0};
    for (int k = 0; k < 3; ++k) {
      const int32_t cv = c.triangles[3 * t + k];
      u += w[k] / s * c.uv[2 * cv], v += w[k] / s * c.uv[2 * cv + 1];
      for (int d = 0; d < 3; ++d) p[d] += w[k] / s * mesh_->vertices[3 * c.vertices[cv] + d];
    }
    points.insert(points.end(), {u, v});
    expected.insert(expected.end(), p, p + 3);
    faces.push_back(static_cast<int32_t>(t));
  }
  const recon::UvLocation at = recon::UvLocator(c.uv, c.triangles).locate(points);
  EXPECT_EQ(at.face, faces);  // a valid chart does not overlap itself
  const Tensor out = lift(c, points, at);
  for (size_t i = 0; i < expected.size(); ++i) EXPECT_NEAR(out.data<double>()[i], expected[i], 1e-10);
}

TEST(UvLocator, OutsidePointsGetTheNearestTriangleClamped) {
  // Two triangles of the unit square.
  const recon::UvLocator locator({0, 0, 1, 0, 1, 1, 0, 1}, {0, 1, 2, 0, 2, 3});
  const recon::UvLocation at = locator.locate({3, 0.5, 0.5, -2, -1, -1, 0.75, 0.25, 0.5, 0.5});
  EXPECT_EQ(at.face, (std::vector<int32_t>{0, 0, 0, 0, 0}));
  EXPECT_EQ(at.inside, (std::vector<char>{0, 0, 0, 1, 1}));
  const std::vector<double> expected = {0, 0.5, 0.5,  0.5, 0.5, 0, 1, 0, 0, 0.25, 0.5, 0.25, 0.5, 0, 0.5};
  for (size_t i = 0; i < expected.size(); ++i) EXPECT_NEAR(at.bary[i], expected[i], 1e-12) << i;
  EXPECT_THROW(recon::UvLocator({0, 0, 1, 0}, {0, 1, 2}), Error);
}

TEST(Lift, RefusesAGradientOnTheChartAndADegenerateTriangle) {
  const Tensor uv = Tensor::from_vector<double>({0.2, 0.2}, Shape{1, 2});
  const Tensor data = Tensor::from_vector<double>({1, 2, 3}, Shape{3, 1});
  Tensor chart = Tensor::from_vector<double>({0, 0, 1, 0, 0, 1}, Shape{3, 2});
  const Tensor tri = Tensor::from_vector<int32_t>({0, 1, 2}, Shape{1, 3}), face = Tensor::from_vector<int32_t>({0}, Shape{1});
  EXPECT_NEAR(recon::lift(uv, data, chart, tri, face).data<double>()[0], 0.6 * 1 + 0.2 * 2 + 0.2 * 3, 1e-15);
  chart.set_requires_grad();
  EXPECT_THROW(recon::lift(uv, data, chart, tri, face), Error);
  const Tensor flat = Tensor::from_vector<double>({0, 0, 1, 0, 2, 0}, Shape{3, 2});
  EXPECT_THROW(recon::lift(uv, data, flat, tri, face), Error);
  EXPECT_THROW(recon::lift(uv, data, chart.detach(), tri, Tensor::from_vector<int32_t>({1}, Shape{1})), Error);
}

}  // namespace
