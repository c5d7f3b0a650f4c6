// recon::sample_chart_boundaries on real atlases: the samples every chart's boundary
// gets are shared, vertex for vertex, with its neighbours, lie on the input's edges,
// and sit at the chart's UV positions of those points.
#include "geograd/recon/chart_boundaries.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <utility>

#include "geograd/io/mesh_io.h"
#include "geograd/recon/charts.h"
#include "geograd/recon/uv_locate.h"

namespace {

using namespace geograd;

double dist3(const std::vector<double>& a, size_t i, const std::vector<double>& b, size_t j) {
  return std::sqrt((a[3 * i] - b[3 * j]) * (a[3 * i] - b[3 * j]) + (a[3 * i + 1] - b[3 * j + 1]) * (a[3 * i + 1] - b[3 * j + 1]) +
                   (a[3 * i + 2] - b[3 * j + 2]) * (a[3 * i + 2] - b[3 * j + 2]));
}

void check_atlas(const std::string& path, double edge_fraction, bool closed) {
  const io::TriangleSoup mesh = io::read_mesh(path);
  const recon::Charts charts = recon::make_charts(mesh);
  ASSERT_GE(charts.charts.size(), 2u) << path;
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (int64_t v = 0; v < mesh.num_vertices(); ++v)
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], mesh.vertices[3 * v + k]), hi[k] = std::max(hi[k], mesh.vertices[3 * v + k]);
  const double L = edge_fraction * std::hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
  const recon::ChartBoundaries b = recon::sample_chart_boundaries(mesh, charts, L);
  ASSERT_EQ(b.chart_samples.size(), charts.charts.size());

  // Each directed sample edge once; on a closed mesh with every face charted, each
  // in both directions (the two charts beside it walk it oppositely).
  std::map<std::pair<int32_t, int32_t>, int> directed;
  for (size_t c = 0; c < charts.charts.size(); ++c) {
    const auto& ids = b.chart_samples[c];
    ASSERT_GE(ids.size(), 3u) << path << " chart " << c;
    ASSERT_EQ(b.chart_uv[c].size(), 2 * ids.size());
    for (size_t i = 0; i < ids.size(); ++i) {
      const int32_t s = ids[i], t = ids[(i + 1) % ids.size()];
      EXPECT_EQ(++directed[std::make_pair(s, t)], 1) << path << " chart " << c << " sample edge " << s << "-" << t;
      // Neighbouring samples: about L apart (never much more; less where a curve is short).
      EXPECT_LT(dist3(b.samples, s, b.samples, t), 2.5 * L) << path << " chart " << c;
    }
    // The UV of each sample lifts, through the chart's own map, to the sample.
    const recon::Chart& chart = charts.charts[c];
    const recon::UvLocator locator(chart.uv, chart.triangles);
    const recon::UvLocation where = locator.locate(b.chart_uv[c]);
    for (size_t i = 0; i < ids.size(); ++i) {
      std::vector<double> x(3, 0.0);
      for (int k = 0; k < 3; ++k) {
        const int32_t v = chart.vertices[chart.triangles[3 * where.face[i] + k]];
        for (int d = 0; d < 3; ++d) x[d] += where.bary[3 * i + k] * mesh.vertices[3 * v + d];
      }
      EXPECT_LT(dist3(x, 0, b.samples, ids[i]), 1e-9 * L / edge_fraction) << path << " chart " << c << " sample " << i;
    }
  }
  if (!charts.failed.empty()) return;
  // Edges with one chart beside them are the mesh's own boundary: closed loops (as
  // many in as out at every sample), none on a closed mesh.
  std::map<int32_t, int> balance;
  int one_sided = 0;
  for (const auto& [e, count] : directed)
    if (!directed.count({e.second, e.first})) ++one_sided, ++balance[e.first], --balance[e.second];
  if (closed) EXPECT_EQ(one_sided, 0) << path;
  else EXPECT_GT(one_sided, 0) << path;
  for (const auto& [v, in_out] : balance) EXPECT_EQ(in_out, 0) << path << ": sample " << v;
}

TEST(ChartBoundaries, SharedBetweenChartsOnClosedMeshes) {
  check_atlas(std::string(GEOGRAD_SHARED_DATA) + "/libigl-tutorial-data/fandisk.off", 0.02, true);
  check_atlas(std::string(GEOGRAD_SHARED_DATA) + "/common-3d-test-models/data/spot.obj", 0.03, true);
}

TEST(ChartBoundaries, OpenMeshBoundaryIsSampledToo) {
  check_atlas(std::string(GEOGRAD_SHARED_DATA) + "/libigl-tutorial-data/camelhead.off", 0.02, false);
}

}  // namespace
