#pragma once
// Two interleaved spiral arms in the plane (class 0 and class 1), drawn from our
// own Rng so every run and platform sees the same points.
#include <cmath>
#include <cstdint>
#include <vector>

#include "geograd/core/random.h"
#include "geograd/tensor/tensor.h"

namespace geograd::testing {

struct Spirals {
  Tensor x;       // (2n, 2) float32
  Tensor labels;  // (2n) int32
};

// Arm k at parameter t in [0, 1): radius 0.1 + t, angle 3 pi t + k pi, plus
// Gaussian jitter of `noise` on each coordinate; 1.5 turns per arm.
inline Spirals make_spirals(int64_t per_class, uint64_t seed, double noise = 0.02) {
  Rng rng(seed);
  std::vector<float> xy;
  std::vector<int32_t> y;
  for (int k = 0; k < 2; ++k)
    for (int64_t i = 0; i < per_class; ++i) {
      const double t = static_cast<double>(i) / static_cast<double>(per_class);
      const double r = 0.1 + t, a = 3 * M_PI * t + k * M_PI;
      xy.push_back(static_cast<float>(r * std::cos(a) + rng.normal(0, noise)));
      xy.push_back(static_cast<float>(r * std::sin(a) + rng.normal(0, noise)));
      y.push_back(k);
    }
  const int64_t n = 2 * per_class;
  return {Tensor::from_vector(xy, Shape{n, 2}), Tensor::from_vector(y, Shape{n})};
}

// Fraction of rows whose arg-max logit is the label (logits (N, 2)).
inline double accuracy(const Tensor& logits, const Tensor& labels) {
  const float* l = logits.data<float>();
  const int32_t* y = labels.data<int32_t>();
  int64_t right = 0;
  for (int64_t i = 0; i < labels.numel(); ++i) right += (l[2 * i + 1] > l[2 * i]) == (y[i] == 1);
  return static_cast<double>(right) / static_cast<double>(labels.numel());
}

}  // namespace geograd::testing
