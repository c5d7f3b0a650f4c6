// Losses against values printed by PyTorch 2.x (torch.nn.functional, float64)
// for the same inputs, plus hand-computed checks and shape errors.
#include <gtest/gtest.h>

#include <cmath>

#include "geograd/ops/ops.h"

using namespace geograd;

namespace {
Tensor reals(const std::vector<double>& v, const Shape& s) { return Tensor::from_vector(v, s); }
Tensor ints(const std::vector<int32_t>& v, const Shape& s) { return Tensor::from_vector(v, s); }

const Tensor& logits() {
  static const Tensor x = reals({1.0, -0.5, 2.0, 0.3, 0.2, 0.1, -1.0, 1.5, -0.7, 0.9, 0.4, 0.0,
                                 2.2, -1.3, 0.5, 0.8, 0.0, 0.6, -0.2, -0.9}, {5, 4});
  return x;
}
const Tensor& targets() {
  static const Tensor t = ints({2, 0, -100, 3, 1}, {5});
  return t;
}
const Tensor& class_weights() {
  static const Tensor w = reals({0.5, 1.0, 2.0, 1.5}, {4});
  return w;
}
CrossEntropyOptions options(bool weights, double smoothing, Reduction r = Reduction::Mean) {
  CrossEntropyOptions o;
  if (weights) o.weights = class_weights();
  o.label_smoothing = smoothing, o.reduction = r;
  return o;
}
double ce(const CrossEntropyOptions& o) { return cross_entropy(logits(), targets(), o).item(); }
}  // namespace

TEST(CrossEntropy, MatchesTorchWithWeightsIgnoreAndSmoothing) {
  EXPECT_NEAR(ce(options(true, 0.2)), 1.21731376253499, 1e-13);
  EXPECT_NEAR(ce(options(true, 0.2, Reduction::Sum)), 6.08656881267495, 1e-12);
  EXPECT_NEAR(ce(options(false, 0.2)), 1.3230308373639919, 1e-13);
  EXPECT_NEAR(ce(options(true, 0.0)), 1.0661969938277394, 1e-13);
  EXPECT_NEAR(ce(options(false, 0.0)), 1.2092808373639918, 1e-13);
  // An ignore_index that is a real class: rows of class 0 drop out.
  CrossEntropyOptions o = options(true, 0.1);
  o.ignore_index = 0;
  EXPECT_NEAR(cross_entropy(logits(), ints({2, 0, 0, 3, 1}, {5}), o).item(), 1.039297505785753, 1e-13);
}

TEST(CrossEntropy, HandComputedFormula) {
  // mean = [(1 - e) sum_i w[t_i] (-lp[i, t_i]) + e / C sum_i sum_c w[c] (-lp[i, c])] / sum_i w[t_i]
  // over the rows not ignored, lp = log_softmax of each row.
  const double e = 0.2, C = 4;
  const auto x = logits().to_vector<double>();
  const auto w = class_weights().to_vector<double>();
  const std::vector<int> t = {2, 0, -100, 3, 1};
  double nll = 0, smooth = 0, wsum = 0;
  for (int i = 0; i < 5; ++i) {
    if (t[i] < 0) continue;
    double lse = 0;
    for (int c = 0; c < 4; ++c) lse += std::exp(x[i * 4 + c]);
    lse = std::log(lse);
    nll += w[t[i]] * (lse - x[i * 4 + t[i]]);
    for (int c = 0; c < 4; ++c) smooth += w[c] * (lse - x[i * 4 + c]);
    wsum += w[t[i]];
  }
  EXPECT_NEAR(ce(options(true, e)), ((1 - e) * nll + e / C * smooth) / wsum, 1e-14);
}

TEST(CrossEntropy, SegmentationLayoutIsChannelsLast) {
  // torch: F.cross_entropy(x.permute(0, 2, 1), t, weight=w, label_smoothing=0.2) with
  // x the first four rows of logits() as (2, 2, 4).
  const Tensor x = reshape(slice(logits(), 0, 0, 4), {2, 2, 4});
  EXPECT_NEAR(cross_entropy(x, ints({2, 0, -100, 3}, {2, 2}), options(true, 0.2)).item(), 1.260271348411592, 1e-13);
}

TEST(NllLoss, WeightedMeanAndAllIgnoredIsNaN) {
  const Tensor lp = log_softmax(logits(), 1);
  EXPECT_NEAR(nll_loss(lp, targets(), {class_weights()}).item(), 1.0661969938277394, 1e-13);
  EXPECT_TRUE(std::isnan(nll_loss(lp, ints({-100, -100, -100, -100, -100}, {5})).item()));
}

TEST(RegressionLosses, MatchTorch) {
  const Tensor p = reals({0.5, -1.2, 2.0, 0.1, -0.3, 0.8}, {6});
  const Tensor q = reals({0.1, -0.2, 3.5, 0.0, -0.35, -0.8}, {6});
  EXPECT_NEAR(mse_loss(p, q).item(), 0.9970833333333333, 1e-15);
  EXPECT_NEAR(l1_loss(p, q).item(), 0.775, 1e-15);
  EXPECT_NEAR(smooth_l1_loss(p, q, 0.5).item(), 0.5870833333333333, 1e-15);
  EXPECT_NEAR(smooth_l1_loss(p, q, 1.0, Reduction::Sum).item(), 2.6862500000000002, 1e-14);
  EXPECT_NEAR(smooth_l1_loss(p, q, 0.0).item(), 0.775, 1e-15);
  EXPECT_NEAR(clamped_l1_loss(p, q, 0.5).item(), 0.3083333333333334, 1e-15);
  const Tensor y = reals({1.0, 0.0, 1.0, 0.5, 0.0, 1.0}, {6});
  // Logits up to +-40: the stable form must not overflow.
  EXPECT_NEAR(bce_with_logits(p * 20.0, y).item(), 0.18824153460880652, 1e-14);
  EXPECT_NEAR(bce_with_logits(reshape(p, {2, 3}), reshape(y, {2, 3}), reals({2.0, 0.5, 1.0}, {3})).item(),
              0.546735891211313, 1e-14);
}

TEST(Losses, ShapeErrorsNameTheLossAndBothShapes) {
  auto message = [](auto f) {
    try {
      f();
    } catch (const ShapeError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string m = message([] { mse_loss(Tensor::zeros({2, 3}), Tensor::zeros({3, 2})); });
  EXPECT_NE(m.find("mse_loss"), std::string::npos) << m;
  EXPECT_NE(m.find("(2, 3)"), std::string::npos) << m;
  EXPECT_NE(m.find("(3, 2)"), std::string::npos) << m;
  const std::string c = message([] { cross_entropy(Tensor::zeros({4, 3}), ints({0, 1, 2}, {3})); });
  EXPECT_NE(c.find("cross_entropy"), std::string::npos) << c;
  EXPECT_NE(c.find("(4, 3)"), std::string::npos) << c;
  EXPECT_NE(c.find("(3)"), std::string::npos) << c;
  EXPECT_NE(message([] { cross_entropy(Tensor::zeros({2, 3}), ints({0, 3}, {2})); }).find("target class 3"),
            std::string::npos);
  EXPECT_THROW(cross_entropy(Tensor::zeros({2, 3}), Tensor::zeros({2})), ShapeError);
  EXPECT_THROW(l1_loss(Tensor::zeros({2}), Tensor::zeros({2}, DType::F64)), ShapeError);
  EXPECT_THROW(bce_with_logits(Tensor::zeros({2, 3}), Tensor::zeros({2, 3}), Tensor::ones({2})), ShapeError);
}
