// Signed-distance samples around an oriented cloud (see recon/field_samples.h).
#include "geograd/recon/field_samples.h"

#include <cmath>

#include "geograd/core/error.h"
#include "geograd/core/random.h"
#include "geograd/points/knn.h"
#include "geograd/tensor/tensor.h"

namespace geograd::recon {

FieldSamples sample_signed_distances(const std::vector<double>& xyz, const std::vector<double>& normals,
                                     const FieldSampleOptions& o) {
  const int64_t n = static_cast<int64_t>(xyz.size() / 3);
  GEOGRAD_CHECK(n > 0 && xyz.size() % 3 == 0 && normals.size() == xyz.size(), "sample_signed_distances: ",
                xyz.size(), " coordinates and ", normals.size(), " normal components");
  GEOGRAD_CHECK(o.count >= 1 && o.near_share >= 0 && o.near_share <= 1 && o.variance > 0 && std::isfinite(o.variance),
                "sample_signed_distances: ", o.count, " samples, near share ", o.near_share, ", variance ", o.variance);
  Rng rng(o.seed);
  const int64_t near = std::llround(o.near_share * double(o.count));
  FieldSamples s;
  s.points.resize(3 * o.count);
  s.distance.resize(o.count);
  std::vector<double> offset(near);  // the step along the normal of each near sample
  for (int64_t i = 0; i < o.count; ++i) {
    if (i < near) {
      const int64_t p = static_cast<int64_t>(rng.below(static_cast<uint64_t>(n)));
      offset[i] = rng.normal(0, std::sqrt(i < near / 2 ? o.variance : o.variance / 10));
      for (int k = 0; k < 3; ++k) s.points[3 * i + k] = static_cast<float>(xyz[3 * p + k] + offset[i] * normals[3 * p + k]);
    } else {
      for (int k = 0; k < 3; ++k) s.points[3 * i + k] = static_cast<float>(rng.uniform(-1, 1));
    }
  }
  std::vector<float> cloud(xyz.begin(), xyz.end());
  const points::KnnResult nearest =
      points::knn_search(Tensor::from_vector(s.points, Shape{o.count, 3}), Tensor::from_vector(cloud, Shape{n, 3}), 1);
  const int32_t* q = nearest.index.data<int32_t>();
  const float* d2 = nearest.sqdist.data<float>();
  for (int64_t i = 0; i < o.count; ++i) {
    const double to_cloud = std::sqrt(static_cast<double>(d2[i]));
    if (i < near) {
      s.distance[i] = static_cast<float>(std::copysign(std::min(std::abs(offset[i]), to_cloud), offset[i]));
      continue;
    }
    double side = 0;
    for (int k = 0; k < 3; ++k) side += (s.points[3 * i + k] - xyz[3 * q[i] + k]) * normals[3 * q[i] + k];
    s.distance[i] = static_cast<float>(side > 0 ? to_cloud : -to_cloud);
  }
  return s;
}

}  // namespace geograd::recon
