#include "geograd/models/pointcloud/augment.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace geograd::models::pointcloud {

namespace {
// p' = R p for a 3 x 3 row-major R.
void rotate(float* p, int64_t n, const double* R) {
  for (int64_t i = 0; i < n; ++i) {
    const double x = p[3 * i], y = p[3 * i + 1], z = p[3 * i + 2];
    for (int r = 0; r < 3; ++r) p[3 * i + r] = static_cast<float>(R[3 * r] * x + R[3 * r + 1] * y + R[3 * r + 2] * z);
  }
}

// A rotation uniform over SO(3): the unit quaternion of three uniform draws
// (Shoemake, Graphics Gems III).
void uniform_rotation(Rng& rng, double* R) {
  const double u1 = rng.uniform(), a = 6.283185307179586 * rng.uniform(), b = 6.283185307179586 * rng.uniform();
  const double s1 = std::sqrt(1 - u1), s2 = std::sqrt(u1);
  const double w = s2 * std::cos(b), x = s1 * std::sin(a), y = s1 * std::cos(a), z = s2 * std::sin(b);
  const double m[9] = {1 - 2 * (y * y + z * z), 2 * (x * y - w * z),     2 * (x * z + w * y),
                       2 * (x * y + w * z),     1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
                       2 * (x * z - w * y),     2 * (y * z + w * x),     1 - 2 * (x * x + y * y)};
  std::copy(m, m + 9, R);
}

template <class T>
void permute_rows(T* data, int64_t width, const std::vector<int>& order) {
  std::vector<T> copy(data, data + width * static_cast<int64_t>(order.size()));
  for (size_t i = 0; i < order.size(); ++i)
    std::copy_n(copy.data() + order[i] * width, width, data + static_cast<int64_t>(i) * width);
}
}  // namespace

void augment_cloud(float* xyz, float* normals, int32_t* labels, int64_t n, const PointAugment& a, Rng& rng) {
  if (a.rotation != Rotation::None) {
    double R[9];
    if (a.rotation == Rotation::Up) {
      // About y, as PointNet's provider.rotate_point_cloud (p' = p R with
      // R = [[c, 0, s], [0, 1, 0], [-s, 0, c]], the transpose of this one).
      const double angle = rng.uniform() * 6.283185307179586, c = std::cos(angle), s = std::sin(angle);
      const double up[9] = {c, 0, -s, 0, 1, 0, s, 0, c};
      std::copy(up, up + 9, R);
    } else {
      uniform_rotation(rng, R);
    }
    rotate(xyz, n, R);
    if (normals) rotate(normals, n, R);
  }
  if (a.scale_lo != 1 || a.scale_hi != 1) {
    double s[3];
    s[0] = rng.uniform(a.scale_lo, a.scale_hi);
    s[1] = a.scale_per_axis ? rng.uniform(a.scale_lo, a.scale_hi) : s[0];
    s[2] = a.scale_per_axis ? rng.uniform(a.scale_lo, a.scale_hi) : s[0];
    for (int64_t i = 0; i < 3 * n; ++i) xyz[i] = static_cast<float>(xyz[i] * s[i % 3]);
  }
  if (a.translate > 0) {
    const double t[3] = {rng.uniform(-a.translate, a.translate), rng.uniform(-a.translate, a.translate),
                         rng.uniform(-a.translate, a.translate)};
    for (int64_t i = 0; i < 3 * n; ++i) xyz[i] = static_cast<float>(xyz[i] + t[i % 3]);
  }
  if (a.jitter_sigma > 0)
    for (int64_t i = 0; i < 3 * n; ++i) {
      double d = rng.normal(0.0, a.jitter_sigma);
      if (a.jitter_clip > 0) d = std::clamp(d, -a.jitter_clip, a.jitter_clip);
      xyz[i] = static_cast<float>(xyz[i] + d);
    }
  if (a.shuffle) {
    const std::vector<int> order = rng.permutation(static_cast<int>(n));
    permute_rows(xyz, 3, order);
    if (normals) permute_rows(normals, 3, order);
    if (labels) permute_rows(labels, 1, order);
  }
}

}  // namespace geograd::models::pointcloud
