#include "geograd/recon/chart_atlas.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace geograd::recon {

ChartAtlas pack_charts(const std::vector<Chart>& charts) {
  const size_t n = charts.size();
  struct Box {
    double x0, y0, w, h;
  };
  std::vector<Box> box(n);
  double area = 0, widest = 0;
  for (size_t c = 0; c < n; ++c) {
    const std::vector<double>& uv = charts[c].uv;
    double lo[2] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
    double hi[2] = {-lo[0], -lo[1]};
    for (size_t k = 0; k < uv.size(); ++k) lo[k % 2] = std::min(lo[k % 2], uv[k]), hi[k % 2] = std::max(hi[k % 2], uv[k]);
    box[c] = uv.empty() ? Box{0, 0, 0, 0} : Box{lo[0], lo[1], hi[0] - lo[0], hi[1] - lo[1]};
    area += box[c].w * box[c].h;
    widest = std::max(widest, box[c].w);
  }
  const double shelf_width = std::max(std::sqrt(area), widest), gap = 0.01 * shelf_width;
  std::vector<size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return box[a].h > box[b].h; });
  std::vector<double> at_x(n), at_y(n);
  double x = 0, y = 0, shelf_height = 0, used_w = 0;
  for (size_t c : order) {
    if (x > 0 && x + box[c].w > shelf_width) y += shelf_height + gap, x = 0, shelf_height = 0;
    at_x[c] = x, at_y[c] = y;
    x += box[c].w + gap;
    shelf_height = std::max(shelf_height, box[c].h);
    used_w = std::max(used_w, x - gap);
  }
  const double side = std::max(used_w, y + shelf_height);
  ChartAtlas atlas;
  atlas.scale = side > 0 ? 1 / side : 1;
  atlas.offsets.assign(1, 0);
  for (size_t c = 0; c < n; ++c) {
    const std::vector<double>& uv = charts[c].uv;
    for (size_t k = 0; k < uv.size(); k += 2) {
      atlas.texcoords.push_back(std::clamp((uv[k] - box[c].x0 + at_x[c]) * atlas.scale, 0.0, 1.0));
      atlas.texcoords.push_back(std::clamp((uv[k + 1] - box[c].y0 + at_y[c]) * atlas.scale, 0.0, 1.0));
    }
    atlas.offsets.push_back(static_cast<int64_t>(atlas.texcoords.size() / 2));
  }
  return atlas;
}

}  // namespace geograd::recon
