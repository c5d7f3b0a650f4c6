#include "geograd/recon/uv_locate.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "geograd/core/error.h"

namespace geograd::recon {

UvLocator::UvLocator(std::vector<double> uv, std::vector<int32_t> triangles)
    : uv_(std::move(uv)), triangles_(std::move(triangles)) {
  GEOGRAD_CHECK(uv_.size() % 2 == 0 && triangles_.size() % 3 == 0 && !triangles_.empty(), "UvLocator: ",
                uv_.size(), " UV coordinates and ", triangles_.size(),
                " triangle indices (expected V x 2 and at least one triangle x 3)");
  const int64_t V = static_cast<int64_t>(uv_.size() / 2), F = static_cast<int64_t>(triangles_.size() / 3);
  for (int32_t i : triangles_) GEOGRAD_CHECK(i >= 0 && i < V, "UvLocator: vertex ", i, " out of range for ", V);
  for (double c : uv_) GEOGRAD_CHECK(std::isfinite(c), "UvLocator: a UV coordinate is not finite");
  double x1 = -std::numeric_limits<double>::infinity(), y1 = x1;
  x0_ = y0_ = std::numeric_limits<double>::infinity();
  for (int32_t i : triangles_) {
    x0_ = std::min(x0_, uv_[2 * i]), x1 = std::max(x1, uv_[2 * i]);
    y0_ = std::min(y0_, uv_[2 * i + 1]), y1 = std::max(y1, uv_[2 * i + 1]);
  }
  const double w = x1 - x0_, h = y1 - y0_;
  cell_ = std::max(std::sqrt(std::max(w * h, 0.0) / static_cast<double>(F)), 1e-12 * std::max({w, h, 1.0}));
  nx_ = std::clamp<int64_t>(static_cast<int64_t>(w / cell_) + 1, 1, 4096);
  ny_ = std::clamp<int64_t>(static_cast<int64_t>(h / cell_) + 1, 1, 4096);
  cell_ = std::max({cell_, w / static_cast<double>(nx_), h / static_cast<double>(ny_)});
  auto covered = [&](int64_t f, auto&& visit) {
    const int32_t* c = &triangles_[3 * f];
    double lo[2] = {uv_[2 * c[0]], uv_[2 * c[0] + 1]}, hi[2] = {lo[0], lo[1]};
    for (int k = 1; k < 3; ++k)
      for (int d = 0; d < 2; ++d) lo[d] = std::min(lo[d], uv_[2 * c[k] + d]), hi[d] = std::max(hi[d], uv_[2 * c[k] + d]);
    const int64_t cx0 = std::clamp<int64_t>(static_cast<int64_t>((lo[0] - x0_) / cell_), 0, nx_ - 1),
                  cx1 = std::clamp<int64_t>(static_cast<int64_t>((hi[0] - x0_) / cell_), 0, nx_ - 1),
                  cy0 = std::clamp<int64_t>(static_cast<int64_t>((lo[1] - y0_) / cell_), 0, ny_ - 1),
                  cy1 = std::clamp<int64_t>(static_cast<int64_t>((hi[1] - y0_) / cell_), 0, ny_ - 1);
    for (int64_t cy = cy0; cy <= cy1; ++cy)
      for (int64_t cx = cx0; cx <= cx1; ++cx) visit(cell(cx, cy));
  };
  offsets_.assign(nx_ * ny_ + 1, 0);
  for (int64_t f = 0; f < F; ++f) covered(f, [&](int64_t c) { ++offsets_[c + 1]; });
  for (int64_t c = 0; c < nx_ * ny_; ++c) offsets_[c + 1] += offsets_[c];
  members_.resize(offsets_.back());
  std::vector<int64_t> fill(offsets_.begin(), offsets_.end() - 1);
  for (int64_t f = 0; f < F; ++f) covered(f, [&](int64_t c) { members_[fill[c]++] = static_cast<int32_t>(f); });
}

UvLocator::Hit UvLocator::closest(int32_t face, double x, double y) const {
  const int32_t* c = &triangles_[3 * face];
  const double ax = uv_[2 * c[0]], ay = uv_[2 * c[0] + 1], bx = uv_[2 * c[1]], by = uv_[2 * c[1] + 1],
               cx = uv_[2 * c[2]], cy = uv_[2 * c[2] + 1];
  Hit hit;
  hit.face = face;
  const double det = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
  if (det != 0) {
    const double b1 = ((x - ax) * (cy - ay) - (y - ay) * (cx - ax)) / det;
    const double b2 = ((bx - ax) * (y - ay) - (by - ay) * (x - ax)) / det;
    if (b1 >= 0 && b2 >= 0 && b1 + b2 <= 1) {
      hit.bary[0] = 1 - b1 - b2, hit.bary[1] = b1, hit.bary[2] = b2;
      return hit;
    }
  }
  // Outside (or a degenerate triangle): the nearest point of the three edges.
  hit.dist2 = std::numeric_limits<double>::infinity();
  const double px[3] = {ax, bx, cx}, py[3] = {ay, by, cy};
  for (int k = 0; k < 3; ++k) {
    const int l = (k + 1) % 3;
    const double ex = px[l] - px[k], ey = py[l] - py[k], len2 = ex * ex + ey * ey;
    const double t = len2 > 0 ? std::clamp(((x - px[k]) * ex + (y - py[k]) * ey) / len2, 0.0, 1.0) : 0.0;
    const double dx = px[k] + t * ex - x, dy = py[k] + t * ey - y, d2 = dx * dx + dy * dy;
    if (d2 < hit.dist2) {
      hit.dist2 = d2;
      hit.bary[0] = hit.bary[1] = hit.bary[2] = 0;
      hit.bary[k] = 1 - t, hit.bary[l] = t;
    }
  }
  return hit;
}

UvLocation UvLocator::locate(const std::vector<double>& points) const {
  GEOGRAD_CHECK(points.size() % 2 == 0, "UvLocator::locate: ", points.size(), " coordinates (expected n x 2)");
  const size_t n = points.size() / 2;
  UvLocation out;
  out.face.resize(n);
  out.bary.resize(3 * n);
  out.inside.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const double x = points[2 * i], y = points[2 * i + 1];
    GEOGRAD_CHECK(std::isfinite(x) && std::isfinite(y), "UvLocator::locate: point ", i, " is not finite");
    const int64_t cx = std::clamp<int64_t>(static_cast<int64_t>(std::floor((x - x0_) / cell_)), 0, nx_ - 1),
                  cy = std::clamp<int64_t>(static_cast<int64_t>(std::floor((y - y0_) / cell_)), 0, ny_ - 1);
    Hit best;
    best.dist2 = std::numeric_limits<double>::infinity();
    // Rings of cells around the (clamped) cell of the point; after ring r every
    // unvisited cell is farther than r cells from the point's projection onto the grid.
    for (int64_t r = 0; r <= std::max(nx_, ny_); ++r) {
      for (int64_t gy = cy - r; gy <= cy + r; ++gy)
        for (int64_t gx = cx - r; gx <= cx + r; ++gx) {
          if (gx < 0 || gy < 0 || gx >= nx_ || gy >= ny_) continue;
          if (std::max(std::abs(gx - cx), std::abs(gy - cy)) != r) continue;
          for (int64_t p = offsets_[cell(gx, gy)]; p < offsets_[cell(gx, gy) + 1]; ++p) {
            const Hit h = closest(members_[p], x, y);
            if (h.dist2 < best.dist2 || (h.dist2 == best.dist2 && h.face < best.face)) best = h;
          }
        }
      if (best.face >= 0 && (best.dist2 == 0 || best.dist2 <= (r * cell_) * (r * cell_))) break;
    }
    out.face[i] = best.face;
    std::copy(best.bary, best.bary + 3, &out.bary[3 * i]);
    out.inside[i] = best.dist2 == 0;
  }
  return out;
}

}  // namespace geograd::recon
