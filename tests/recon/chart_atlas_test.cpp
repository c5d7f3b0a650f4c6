// recon::pack_charts: every chart inside [0, 1]^2, no two charts' boxes overlapping,
// one common scale (shapes kept), the longer side of the packing filled.
#include "geograd/recon/chart_atlas.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "geograd/io/mesh_io.h"

namespace {

using namespace geograd;

TEST(ChartAtlas, ChartsSideBySideInTheUnitSquareAtOneScale) {
  const io::TriangleSoup mesh = io::read_mesh(std::string(GEOGRAD_SHARED_DATA) + "/libigl-tutorial-data/bumpy.off");
  const recon::Charts charts = recon::make_charts(mesh);
  ASSERT_GE(charts.charts.size(), 2u);
  const recon::ChartAtlas atlas = recon::pack_charts(charts.charts);
  ASSERT_EQ(atlas.offsets.size(), charts.charts.size() + 1);
  std::vector<std::array<double, 4>> boxes;  // x0, y0, x1, y1
  double far = 0;
  for (size_t c = 0; c < charts.charts.size(); ++c) {
    const recon::Chart& chart = charts.charts[c];
    ASSERT_EQ(atlas.offsets[c + 1] - atlas.offsets[c], static_cast<int64_t>(chart.vertices.size()));
    std::array<double, 4> b = {1e300, 1e300, -1e300, -1e300};
    for (size_t v = 0; v < chart.vertices.size(); ++v) {
      const double* t = &atlas.texcoords[2 * (atlas.offsets[c] + v)];
      b = {std::min(b[0], t[0]), std::min(b[1], t[1]), std::max(b[2], t[0]), std::max(b[3], t[1])};
      // Distances to the chart's first vertex are scaled, not distorted.
      const double* t0 = &atlas.texcoords[2 * atlas.offsets[c]];
      EXPECT_NEAR(std::hypot(t[0] - t0[0], t[1] - t0[1]),
                  atlas.scale * std::hypot(chart.uv[2 * v] - chart.uv[0], chart.uv[2 * v + 1] - chart.uv[1]), 1e-9);
    }
    EXPECT_GE(b[0], 0);
    EXPECT_GE(b[1], 0);
    EXPECT_LE(b[2], 1);
    EXPECT_LE(b[3], 1);
    far = std::max({far, b[2], b[3]});
    boxes.push_back(b);
  }
  EXPECT_NEAR(far, 1.0, 1e-9);
  for (size_t i = 0; i < boxes.size(); ++i)
    for (size_t j = i + 1; j < boxes.size(); ++j) {
      const bool apart = boxes[i][2] < boxes[j][0] || boxes[j][2] < boxes[i][0] || boxes[i][3] < boxes[j][1] ||
                         boxes[j][3] < boxes[i][1];
      EXPECT_TRUE(apart) << "charts " << i << " and " << j;
    }
  EXPECT_TRUE(recon::pack_charts({}).texcoords.empty());
}

}  // namespace
