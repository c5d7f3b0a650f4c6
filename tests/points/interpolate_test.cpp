// three_nn / inverse_distance_weights / interpolate: values by hand, weights sum
// to one, exact reproduction at coincident points, the m < 3 case, and the
// backward against a dense reference (the gradcheck is in tests/ops/points_cases.cpp).
#include "geograd/points/interpolate.h"

#include <gtest/gtest.h>

#include "geograd/core/random.h"

namespace geograd::points {
namespace {

TEST(Interpolate, WeightsByHand) {
  // Known points at x = 0, 1, 3, 10; unknown at x = 0.5: nearest 0 and 1 (d2 = 0.25),
  // then 3 (d2 = 6.25): w = (4, 4, 0.16) / 8.16.
  const Tensor known = Tensor::from_vector<double>({0, 0, 0, 1, 0, 0, 3, 0, 0, 10, 0, 0}, Shape{1, 4, 3});
  const Tensor unknown = Tensor::from_vector<double>({0.5, 0, 0}, Shape{1, 1, 3});
  const KnnResult nn = three_nn(unknown, known);
  EXPECT_EQ(nn.index.to_vector<int32_t>(), (std::vector<int32_t>{0, 1, 2}));
  const std::vector<double> w = inverse_distance_weights(nn.sqdist).to_vector<double>();
  EXPECT_NEAR(w[0], 4 / 8.16, 1e-12);
  EXPECT_NEAR(w[1], 4 / 8.16, 1e-12);
  EXPECT_NEAR(w[2], 0.16 / 8.16, 1e-12);
  // Features f = (x, 2x): interpolated value is sum w_k f_k.
  const Tensor f = Tensor::from_vector<double>({0, 0, 1, 2, 3, 6, 10, 20}, Shape{1, 4, 2});
  const std::vector<double> out = three_interpolate(unknown, known, f).to_vector<double>();
  const double want = (4 * 0 + 4 * 1 + 0.16 * 3) / 8.16;
  EXPECT_NEAR(out[0], want, 1e-12);
  EXPECT_NEAR(out[1], 2 * want, 1e-12);
}

TEST(Interpolate, CoincidentPointReproducesItsFeature) {
  Rng rng(2);
  Tensor known = Tensor::empty(Shape{2, 20, 3}), f = Tensor::empty(Shape{2, 20, 5});
  for (int64_t i = 0; i < known.numel(); ++i) known.data<float>()[i] = static_cast<float>(rng.uniform(-1, 1));
  for (int64_t i = 0; i < f.numel(); ++i) f.data<float>()[i] = static_cast<float>(rng.uniform(-1, 1));
  const Tensor out = three_interpolate(known, known, f);  // every unknown sits on a known point
  const std::vector<float> a = out.to_vector<float>(), b = f.to_vector<float>();
  for (size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-6) << i;
  const std::vector<float> w = inverse_distance_weights(three_nn(known, known).sqdist).to_vector<float>();
  for (size_t r = 0; r < w.size() / 3; ++r) EXPECT_NEAR(w[3 * r] + w[3 * r + 1] + w[3 * r + 2], 1.0f, 1e-6);
}

TEST(Interpolate, FewerThanThreeKnownPointsUseWhatExists) {
  const Tensor known = Tensor::from_vector<double>({0, 0, 0, 2, 0, 0}, Shape{1, 2, 3});
  const Tensor unknown = Tensor::from_vector<double>({0.5, 0, 0}, Shape{1, 1, 3});
  const KnnResult nn = three_nn(unknown, known);
  EXPECT_EQ(nn.index.shape(), (Shape{1, 1, 2}));
  const Tensor f = Tensor::from_vector<double>({1, 3}, Shape{1, 2, 1});
  // d2 = 0.25 and 2.25: w = (4, 4/9) / (40/9) = (0.9, 0.1).
  EXPECT_NEAR(three_interpolate(unknown, known, f).item(), 0.9 * 1 + 0.1 * 3, 1e-12);
}

TEST(Interpolate, BackwardMatchesDenseTranspose) {
  // out = W f with W (n x m) sparse; d(sum(out * g))/df = W^T g.
  const Tensor idx = Tensor::from_vector<int32_t>({0, 2, 2, 1, 1, 1, 3, 0, 2}, Shape{1, 3, 3});
  const Tensor w = Tensor::from_vector<double>({0.5, 0.3, 0.2, 0.1, 0.6, 0.3, 0.7, 0.2, 0.1}, Shape{1, 3, 3});
  Tensor f = Tensor::uniform(Shape{1, 4, 2}, -1, 1, DType::F64);
  f.set_requires_grad();
  const Tensor g = Tensor::from_vector<double>({1, -1, 2, 0.5, -3, 4}, Shape{1, 3, 2});
  interpolate(f, idx, w).backward(g);
  std::vector<double> want(8, 0.0);
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 2; ++c)
        want[idx.data<int32_t>()[3 * i + k] * 2 + c] += w.data<double>()[3 * i + k] * g.data<double>()[2 * i + c];
  const std::vector<double> got = f.grad().to_vector<double>();
  for (int i = 0; i < 8; ++i) EXPECT_NEAR(got[i], want[i], 1e-12) << i;
}

TEST(Interpolate, Errors) {
  const Tensor f = Tensor::zeros(Shape{1, 4, 2}, DType::F64);
  const Tensor idx = Tensor::from_vector<int32_t>({0, 1, 4}, Shape{1, 1, 3});
  const Tensor w = Tensor::ones(Shape{1, 1, 3}, DType::F64);
  EXPECT_THROW(interpolate(f, idx, w), ShapeError);  // index 4 out of range
  EXPECT_THROW(interpolate(f, Tensor::zeros(Shape{1, 1, 3}, DType::I32), Tensor::ones(Shape{1, 1, 2}, DType::F64)),
               ShapeError);
  Tensor wg = w.clone();
  wg.set_requires_grad();
  EXPECT_THROW(interpolate(f, Tensor::zeros(Shape{1, 1, 3}, DType::I32), wg), Error);
  EXPECT_THROW(three_nn(Tensor::zeros(Shape{1, 2, 3}), Tensor::zeros(Shape{1, 0, 3})), Error);
}

}  // namespace
}  // namespace geograd::points
