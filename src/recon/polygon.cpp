#include "geograd/recon/polygon.h"

#include <algorithm>
#include <cmath>

namespace geograd::recon {
namespace {

double x(const std::vector<double>& p, size_t i) { return p[2 * i]; }
double y(const std::vector<double>& p, size_t i) { return p[2 * i + 1]; }

// Sign of the turn a -> b -> c.
int orientation(const std::vector<double>& p, size_t a, size_t b, size_t c) {
  const double v = (x(p, b) - x(p, a)) * (y(p, c) - y(p, a)) - (y(p, b) - y(p, a)) * (x(p, c) - x(p, a));
  return (v > 0) - (v < 0);
}

// c on the segment ab, given the three are collinear.
bool on_segment(const std::vector<double>& p, size_t a, size_t b, size_t c) {
  return std::min(x(p, a), x(p, b)) <= x(p, c) && x(p, c) <= std::max(x(p, a), x(p, b)) &&
         std::min(y(p, a), y(p, b)) <= y(p, c) && y(p, c) <= std::max(y(p, a), y(p, b));
}

}  // namespace

double polygon_area(const std::vector<double>& p) {
  const size_t n = p.size() / 2;
  double a = 0;
  for (size_t i = 0; i < n; ++i) {
    const size_t j = (i + 1) % n;
    a += x(p, i) * y(p, j) - y(p, i) * x(p, j);
  }
  return a / 2;
}

bool polygon_contains(const std::vector<double>& p, double px, double py) {
  const size_t n = p.size() / 2;
  bool in = false;
  for (size_t i = 0, j = n - 1; i < n; j = i++)
    if ((y(p, i) > py) != (y(p, j) > py) &&
        px < (x(p, j) - x(p, i)) * (py - y(p, i)) / (y(p, j) - y(p, i)) + x(p, i))
      in = !in;
  return in;
}

bool polygon_crosses_itself(const std::vector<double>& p) {
  const size_t n = p.size() / 2;
  if (n < 3) return true;
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j) {
      const size_t a = i, b = (i + 1) % n, c = j, d = (j + 1) % n;
      if (b == c || d == a) continue;  // neighbouring sides
      const int o1 = orientation(p, a, b, c), o2 = orientation(p, a, b, d), o3 = orientation(p, c, d, a),
                o4 = orientation(p, c, d, b);
      if (o1 != o2 && o3 != o4 && o1 != 0 && o2 != 0 && o3 != 0 && o4 != 0) return true;
      if ((o1 == 0 && on_segment(p, a, b, c)) || (o2 == 0 && on_segment(p, a, b, d)) ||
          (o3 == 0 && on_segment(p, c, d, a)) || (o4 == 0 && on_segment(p, c, d, b)))
        return true;
    }
  return false;
}

double segment_distance(double px, double py, double ax, double ay, double bx, double by) {
  const double dx = bx - ax, dy = by - ay, len2 = dx * dx + dy * dy;
  const double t = len2 > 0 ? std::clamp(((px - ax) * dx + (py - ay) * dy) / len2, 0.0, 1.0) : 0.0;
  return std::hypot(px - ax - t * dx, py - ay - t * dy);
}

}  // namespace geograd::recon
