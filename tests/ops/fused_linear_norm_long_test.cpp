// linear_norm_act on inputs long enough (more than two groups of 4096 rows) for
// the backward pass to sum the weight gradient per group of rows next to dZ:
// every gradient against the unfused chain, and the same bits on 1 and 2 threads.
#include <gtest/gtest.h>

#include <vector>

#include "geograd/core/parallel.h"
#include "geograd/core/random.h"
#include "geograd/ops/fused_linear_norm.h"
#include "geograd/ops/ops.h"

using namespace geograd;

namespace {

constexpr int64_t kRows = 2 * 4096 + 300, kIn = 5, kOut = 7;

struct Params {
  Tensor x, w, b, gamma, beta;
};

Params make(DType dt) {
  manual_seed(5);
  Params p;
  p.x = Tensor::normal(Shape{kRows, kIn}, 0.5, 2.0).to(dt).set_requires_grad();
  p.w = Tensor::normal(Shape{kOut, kIn}, 0, 0.5).to(dt).set_requires_grad();
  p.b = Tensor::normal(Shape{kOut}, 1, 1).to(dt).set_requires_grad();
  p.gamma = Tensor::uniform(Shape{kOut}, 0.5, 1.5).to(dt).set_requires_grad();
  p.beta = Tensor::normal(Shape{kOut}, 0, 0.3).to(dt).set_requires_grad();
  return p;
}

double max_abs_diff(const Tensor& a, const Tensor& b) {
  const auto av = a.to(DType::F64).to_vector<double>(), bv = b.to(DType::F64).to_vector<double>();
  EXPECT_EQ(av.size(), bv.size());
  double worst = 0;
  for (size_t i = 0; i < av.size(); ++i) worst = std::max(worst, std::abs(av[i] - bv[i]));
  return worst;
}

}  // namespace

TEST(LinearNormActLong, GradientsMatchUnfusedChain) {
  Params f = make(DType::F64), r = make(DType::F64);
  const Tensor up = Tensor::normal(Shape{kRows, kOut}, 0, 1).to(DType::F64);
  sum(linear_norm_act(f.x, f.w, f.b, f.gamma, f.beta, Tensor(), Tensor(), LinearNormOptions{}) * up).backward();
  sum(relu(batch_norm(linear(r.x, r.w, r.b), Tensor(), Tensor(), r.gamma, r.beta, true, 0.1)) * up).backward();
  EXPECT_LT(max_abs_diff(f.x.grad(), r.x.grad()), 1e-10);
  EXPECT_LT(max_abs_diff(f.w.grad(), r.w.grad()), 1e-8);
  EXPECT_LT(max_abs_diff(f.gamma.grad(), r.gamma.grad()), 1e-8);
  EXPECT_LT(max_abs_diff(f.beta.grad(), r.beta.grad()), 1e-8);
  // Not trivially passing: the weight gradient is far from zero.
  EXPECT_GT(max_abs_diff(f.w.grad(), Tensor::zeros(f.w.shape(), DType::F64)), 1.0);
}

TEST(LinearNormActLong, SameBitsForOneAndTwoThreads) {
  const int before = num_threads();
  std::vector<std::vector<float>> dw, dx;
  for (int t : {1, 2}) {
    set_num_threads(t);
    Params p = make(DType::F32);
    const Tensor y = linear_norm_act(p.x, p.w, p.b, p.gamma, p.beta, Tensor(), Tensor(), LinearNormOptions{});
    sum(y * y).backward();
    dw.push_back(p.w.grad().to_vector<float>());
    dx.push_back(p.x.grad().to_vector<float>());
  }
  set_num_threads(before);
  EXPECT_EQ(dw[0], dw[1]);
  EXPECT_EQ(dx[0], dx[1]);
}
