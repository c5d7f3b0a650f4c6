#include <gtest/gtest.h>

#include <cmath>

#include "geograd/core/parallel.h"
#include "geograd/core/random.h"
#include "geograd/optim/clip.h"

using namespace geograd;
using namespace geograd::optim;

namespace {
Tensor with_grad(std::vector<double> grad) {
  const Shape s{static_cast<int64_t>(grad.size())};
  Tensor p = Tensor::zeros(s, DType::F64);
  p.set_requires_grad();
  p.set_grad(Tensor::from_vector(grad, s));
  return p;
}
}  // namespace

TEST(ClipGradNorm, ScalesAllGradientsByTheGlobalNorm) {
  Tensor a = with_grad({3, 4}), b = with_grad({12}), none = Tensor::zeros({2}, DType::F64);
  none.set_requires_grad();  // no gradient: ignored
  const double total = clip_grad_norm({a, b, none}, 6.5);
  EXPECT_DOUBLE_EQ(total, 13.0);
  const double c = 6.5 / (13.0 + 1e-6);
  EXPECT_DOUBLE_EQ(a.grad().to_vector<double>()[0], 3 * c);
  EXPECT_DOUBLE_EQ(a.grad().to_vector<double>()[1], 4 * c);
  EXPECT_DOUBLE_EQ(b.grad().item(), 12 * c);
  EXPECT_FALSE(none.grad().defined());
}

TEST(ClipGradNorm, LeavesSmallGradientsUntouched) {
  Tensor a = with_grad({3, 4});
  EXPECT_DOUBLE_EQ(clip_grad_norm({a}, 5.0 + 1e-3), 5.0);
  EXPECT_EQ(a.grad().to_vector<double>(), (std::vector<double>{3, 4}));
}

TEST(ClipGradNorm, OtherNormTypes) {
  Tensor a = with_grad({3, -4}), b = with_grad({-12});
  EXPECT_DOUBLE_EQ(clip_grad_norm({a, b}, 100.0, INFINITY), 12.0);
  EXPECT_DOUBLE_EQ(clip_grad_norm({a, b}, 100.0, 1.0), 19.0);
  EXPECT_NEAR(clip_grad_norm({a, b}, 100.0, 3.0), std::cbrt(27.0 + 64.0 + 1728.0), 1e-12);
  clip_grad_norm({a, b}, 6.0, INFINITY);
  EXPECT_NEAR(b.grad().item(), -12 * 6.0 / (12.0 + 1e-6), 1e-15);
  EXPECT_THROW(clip_grad_norm({a}, 1.0, 0.0), Error);
}

TEST(ClipGradNorm, NonFiniteNormCanThrow) {
  Tensor a = with_grad({1, NAN});
  EXPECT_THROW(clip_grad_norm({a}, 1.0, 2.0, /*error_if_nonfinite=*/true), Error);
  EXPECT_TRUE(std::isnan(clip_grad_norm({a}, 1.0)));
}

TEST(ClipGradNorm, TotalDoesNotDependOnThreadCount) {
  manual_seed(3);
  Tensor p = Tensor::zeros({1 << 20});
  p.set_requires_grad();
  const Tensor g = Tensor::normal({1 << 20}, 0, 1);
  const int saved = num_threads();
  double totals[2];
  for (int threads : {1, 2}) {
    set_num_threads(threads);
    p.set_grad(g.clone());
    totals[threads - 1] = clip_grad_norm({p}, 1e9);
  }
  set_num_threads(saved);
  EXPECT_EQ(totals[0], totals[1]);
  EXPECT_NEAR(totals[0], 1024.0, 5.0);  // sqrt(n) for unit normals
}

TEST(ClipGradValue, ClampsEveryElement) {
  Tensor a = with_grad({-3, 0.5, 2});
  Tensor f = Tensor::zeros({2});
  f.set_requires_grad();
  f.set_grad(Tensor::from_vector<float>({-0.5f, 7.0f}, {2}));
  clip_grad_value({a, f}, 1.0);
  EXPECT_EQ(a.grad().to_vector<double>(), (std::vector<double>{-1, 0.5, 1}));
  EXPECT_EQ(f.grad().to_vector<float>(), (std::vector<float>{-0.5f, 1.0f}));
  EXPECT_THROW(clip_grad_value({a}, -1.0), Error);
}
