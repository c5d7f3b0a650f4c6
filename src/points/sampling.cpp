// Farthest point sampling and ball query (see points/sampling.h for the rules).
#include "geograd/points/sampling.h"

#include <cmath>
#include <limits>

#include "geograd/core/parallel.h"
#include "knn_detail.h"

namespace geograd::points {

namespace {

void check_xyz(const Tensor& xyz, const char* op, const char* what) {
  GEOGRAD_CHECK_SHAPE(xyz.defined() && xyz.dim() == 3 && xyz.size(2) == 3, op, ": ", what,
                      " must be (B, N, 3), got ", xyz.defined() ? xyz.shape().str() : "undefined");
  GEOGRAD_CHECK_SHAPE(is_floating(xyz.dtype()), op, ": ", what, " must be float32 or float64, got ",
                      dtype_name(xyz.dtype()));
  detail::check_finite(xyz, op, what);
}

}  // namespace

Tensor farthest_point_sample(const Tensor& xyz, int64_t m) {
  check_xyz(xyz, "farthest_point_sample", "xyz");
  const int64_t B = xyz.size(0), N = xyz.size(1);
  GEOGRAD_CHECK(m >= 1 && m <= N, "farthest_point_sample: m = ", m, " but the cloud has ", N,
                " points (need 1 <= m <= N)");
  Tensor out = Tensor::empty(Shape{B, m}, DType::I32);
  dispatch_floating(xyz.dtype(), "farthest_point_sample", [&](auto zero) {
    using T = decltype(zero);
    parallel_for(B, 1, [&](int64_t b0, int64_t b1) {
      std::vector<T> dist(static_cast<size_t>(N));
      for (int64_t b = b0; b < b1; ++b) {
        const T* p = xyz.data<T>() + b * N * 3;
        int32_t* pick = out.data<int32_t>() + b * m;
        std::fill(dist.begin(), dist.end(), std::numeric_limits<T>::infinity());
        pick[0] = 0;
        for (int64_t s = 1; s < m; ++s) {
          const T* last = p + pick[s - 1] * 3;
          int64_t best = 0;
          T best_d = T(-1);
          for (int64_t i = 0; i < N; ++i) {
            dist[i] = std::min(dist[i], detail::direct_sqdist(p + i * 3, last, 3));
            if (dist[i] > best_d) best_d = dist[i], best = i;  // strict: ties keep the smaller index
          }
          pick[s] = static_cast<int32_t>(best);
        }
      }
    });
  });
  return out;
}

Tensor ball_query(const Tensor& xyz, const Tensor& centers, double radius, int nsample) {
  check_xyz(xyz, "ball_query", "xyz");
  check_xyz(centers, "ball_query", "centers");
  GEOGRAD_CHECK_SHAPE(centers.size(0) == xyz.size(0) && centers.dtype() == xyz.dtype(), "ball_query: centers ",
                      centers.shape().str(), " ", dtype_name(centers.dtype()), " do not match xyz ",
                      xyz.shape().str(), " ", dtype_name(xyz.dtype()));
  GEOGRAD_CHECK(std::isfinite(radius) && radius > 0, "ball_query: radius = ", radius, " must be positive");
  GEOGRAD_CHECK(nsample >= 1, "ball_query: nsample = ", nsample, " must be at least 1");
  const int64_t B = xyz.size(0), N = xyz.size(1), M = centers.size(1);
  GEOGRAD_CHECK(N >= 1, "ball_query: the cloud is empty: xyz ", xyz.shape().str());
  Tensor out = Tensor::empty(Shape{B, M, nsample}, DType::I32);
  dispatch_floating(xyz.dtype(), "ball_query", [&](auto zero) {
    using T = decltype(zero);
    const T r2 = static_cast<T>(radius * radius);
    parallel_for(B * M, 16, [&](int64_t t0, int64_t t1) {
      for (int64_t t = t0; t < t1; ++t) {
        const T* p = xyz.data<T>() + (t / M) * N * 3;
        const T* c = centers.data<T>() + t * 3;
        int32_t* row = out.data<int32_t>() + t * nsample;
        int found = 0;
        for (int64_t i = 0; i < N && found < nsample; ++i)
          if (detail::direct_sqdist(p + i * 3, c, 3) < r2) row[found++] = static_cast<int32_t>(i);
        if (found == 0) {
          int64_t nearest = 0;
          T best = std::numeric_limits<T>::infinity();
          for (int64_t i = 0; i < N; ++i)
            if (const T d = detail::direct_sqdist(p + i * 3, c, 3); d < best) best = d, nearest = i;
          row[found++] = static_cast<int32_t>(nearest);
        }
        std::fill(row + found, row + nsample, row[0]);
      }
    });
  });
  return out;
}

}  // namespace geograd::points
