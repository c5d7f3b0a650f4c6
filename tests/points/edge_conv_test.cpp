// The fused EdgeConv against the reference's unfused form built from existing ops
// (edge features [x_j - x_i, x_i] -> linear -> BatchNorm over all B*N*k entries ->
// leaky_relu -> max over k): outputs, running statistics and every gradient, in
// train and eval mode, on random data with kNN tables (self included) and on
// tables with repeated neighbours; plus thread-count determinism and errors.
#include <gtest/gtest.h>

#include "geograd/core/parallel.h"
#include "geograd/core/random.h"
#include "geograd/ops/elementwise.h"
#include "geograd/ops/linalg.h"
#include "geograd/ops/normalize.h"
#include "geograd/ops/reduce.h"
#include "geograd/ops/shape.h"
#include "geograd/points/edge_conv.h"
#include "geograd/points/knn.h"

using namespace geograd;

namespace {

struct Params {
  Tensor x, weight, gamma, beta, rm, rv;
};

Params make_params(int64_t B, int64_t N, int64_t C, int64_t Cout, DType dt) {
  Params p;
  p.x = Tensor::uniform({B, N, C}, -1, 1, dt).set_requires_grad();
  p.weight = Tensor::uniform({Cout, 2 * C}, -0.5, 0.5, dt).set_requires_grad();
  Tensor g = Tensor::uniform({Cout}, 0.3, 1.2, DType::F64);
  for (int64_t c = 0; c < Cout; c += 3) g.data<double>()[c] *= -1;  // both signs of gamma
  p.gamma = g.to(dt).set_requires_grad();
  p.beta = Tensor::uniform({Cout}, -0.3, 0.3, dt).set_requires_grad();
  p.rm = Tensor::uniform({Cout}, -0.2, 0.2, dt);
  p.rv = Tensor::uniform({Cout}, 0.5, 1.5, dt);
  return p;
}

// Tensor::clone() of each leaf, with requires_grad again.
Params copy(const Params& p) {
  Params c;
  c.x = p.x.clone().set_requires_grad();
  c.weight = p.weight.clone().set_requires_grad();
  c.gamma = p.gamma.clone().set_requires_grad();
  c.beta = p.beta.clone().set_requires_grad();
  c.rm = p.rm.clone();
  c.rv = p.rv.clone();
  return c;
}

Tensor reference(const Params& p, const Tensor& idx, bool training, double momentum) {
  const int64_t B = p.x.size(0), N = p.x.size(1), K = idx.size(2), Cout = p.weight.size(0);
  Tensor y = linear(points::neighbour_offsets_and_centres(p.x, idx), p.weight);  // (B, N, K, Cout)
  y = batch_norm(reshape(y, {B * N * K, Cout}), p.rm, p.rv, p.gamma, p.beta, training, momentum, 1e-5);
  return max(reshape(leaky_relu(y, 0.2), {B, N, K, Cout}), {2});
}

Tensor fused(const Params& p, const Tensor& idx, bool training, double momentum) {
  points::EdgeConvOptions o;
  o.training = training;
  o.momentum = momentum;
  return points::edge_conv(p.x, idx, p.weight, p.gamma, p.beta, p.rm, p.rv, o);
}

double max_rel(const Tensor& a, const Tensor& b) {
  EXPECT_EQ(a.shape(), b.shape());
  const auto u = a.to(DType::F64).to_vector<double>(), v = b.to(DType::F64).to_vector<double>();
  double err = 0, scale = 1e-30;
  for (size_t i = 0; i < u.size(); ++i) err = std::max(err, std::abs(u[i] - v[i])), scale = std::max(scale, std::abs(v[i]));
  return err / scale;
}

// Runs both forms with the same upstream gradient and compares everything.
void expect_same(const Params& p, const Tensor& idx, bool training, double tol) {
  Params a = copy(p), b = copy(p);
  const Tensor out_f = fused(a, idx, training, 0.1);
  const Tensor out_r = reference(b, idx, training, 0.1);
  EXPECT_LE(max_rel(out_f, out_r), tol) << "output";
  const Tensor seed = Tensor::uniform(out_r.shape(), -1, 1, out_r.dtype());
  out_f.backward(seed);
  out_r.backward(seed);
  EXPECT_LE(max_rel(a.rm, b.rm), tol) << "running_mean";
  EXPECT_LE(max_rel(a.rv, b.rv), tol) << "running_var";
  EXPECT_LE(max_rel(a.x.grad(), b.x.grad()), tol) << "grad x";
  EXPECT_LE(max_rel(a.weight.grad(), b.weight.grad()), tol) << "grad weight";
  EXPECT_LE(max_rel(a.gamma.grad(), b.gamma.grad()), tol) << "grad gamma";
  EXPECT_LE(max_rel(a.beta.grad(), b.beta.grad()), tol) << "grad beta";
}

// Rows of random neighbours with many repeats (exact ties in the max).
Tensor repeated_table(int64_t B, int64_t N, int64_t K) {
  std::vector<int32_t> v(B * N * K);
  for (auto& i : v) i = static_cast<int32_t>(global_rng().below(3));
  return Tensor::from_vector(v, {B, N, K});
}

}  // namespace

TEST(EdgeConv, FusedMatchesUnfusedTrainFloat64) {
  manual_seed(1);
  for (int k : {1, 4, 10}) {
    Params p = make_params(2, 24, 5, 70, DType::F64);
    expect_same(p, points::knn(p.x.detach(), k), true, 1e-11);
  }
}

TEST(EdgeConv, FusedMatchesUnfusedEvalFloat64) {
  manual_seed(2);
  Params p = make_params(3, 16, 4, 8, DType::F64);
  expect_same(p, points::knn(p.x.detach(), 6), false, 1e-11);
}

TEST(EdgeConv, FusedMatchesUnfusedWithRepeatedNeighbours) {
  manual_seed(3);
  Params p = make_params(2, 12, 3, 6, DType::F64);
  expect_same(p, repeated_table(2, 12, 5), true, 1e-11);
  expect_same(p, repeated_table(2, 12, 5), false, 1e-11);
}

TEST(EdgeConv, FusedMatchesUnfusedFloat32) {
  manual_seed(4);
  Params p = make_params(2, 64, 16, 32, DType::F32);
  expect_same(p, points::knn(p.x.detach(), 8), true, 2e-4);
}

TEST(EdgeConv, SameBitsForAnyThreadCount) {
  manual_seed(5);
  Params p = make_params(3, 50, 6, 130, DType::F32);
  const Tensor idx = points::knn(p.x.detach(), 7);
  const int threads = num_threads();
  std::vector<std::vector<float>> results;
  for (int t : {1, 2, 3}) {
    set_num_threads(t);
    Params a = copy(p);
    const Tensor out = fused(a, idx, true, 0.1);
    out.backward(Tensor::ones(out.shape()));
    std::vector<float> all = out.to_vector<float>();
    for (const Tensor& g : {a.x.grad(), a.weight.grad(), a.gamma.grad(), a.rv})
      for (float v : g.to_vector<float>()) all.push_back(v);
    results.push_back(all);
  }
  set_num_threads(threads);
  EXPECT_EQ(results[0], results[1]);
  EXPECT_EQ(results[0], results[2]);
}

TEST(EdgeConv, ModuleFormCountsBatchesAndUsesRunningStatsInEval) {
  manual_seed(6);
  nn::BatchNorm bn(8);
  Tensor x = Tensor::uniform({2, 10, 3}, -1, 1), w = Tensor::uniform({8, 6}, -1, 1);
  const Tensor idx = points::knn(x, 4);
  points::edge_conv(x, idx, w, bn);
  EXPECT_EQ(bn.num_batches_tracked.to_vector<int64_t>()[0], 1);
  EXPECT_NE(bn.running_mean.to_vector<float>(), std::vector<float>(8, 0.0f));
  bn.eval();
  const Tensor rm = bn.running_mean.clone();
  const Tensor a = points::edge_conv(x, idx, w, bn), b = points::edge_conv(x, idx, w, bn);
  EXPECT_EQ(a.to_vector<float>(), b.to_vector<float>());
  EXPECT_EQ(bn.running_mean.to_vector<float>(), rm.to_vector<float>()) << "eval must not update statistics";
  EXPECT_EQ(bn.num_batches_tracked.to_vector<int64_t>()[0], 1);
}

TEST(EdgeConv, ClearErrors) {
  Tensor x = Tensor::uniform({1, 5, 3}, -1, 1), w = Tensor::uniform({4, 6}, -1, 1);
  Tensor g = Tensor::ones({4}), b = Tensor::zeros({4});
  auto message = [&](const Tensor& xx, const Tensor& idx, const Tensor& ww) {
    try {
      points::edge_conv(xx, idx, ww, g, b, Tensor(), Tensor());
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const Tensor good = Tensor::from_vector(std::vector<int32_t>(10, 0), {1, 5, 2});
  EXPECT_NE(message(x, Tensor::from_vector(std::vector<int32_t>(10, 5), {1, 5, 2}), w).find("edge_conv_max (idx"),
            std::string::npos);
  EXPECT_NE(message(x, Tensor::from_vector(std::vector<int32_t>(8, 0), {1, 4, 2}), w).find("idx must be (B, N, k)"),
            std::string::npos);
  EXPECT_NE(message(x, good, Tensor::uniform({4, 5}, -1, 1)).find("weight"), std::string::npos);
  points::EdgeConvOptions eval;
  eval.training = false;
  const Tensor rm = Tensor::zeros({4});
  EXPECT_THROW(points::edge_conv(x, good, w, g, b, rm, Tensor(), eval), ShapeError);
  EXPECT_EQ(message(x, good, w), "no error");
}

// Features far from 0 (|mean| >> sigma): float32 statistics and gradients stay
// close to the float64 reference (the one-pass sums are shifted by a pivot;
// without it the output is 2.5% off and grad x 11%).
TEST(EdgeConv, LargeMeanFloat32AgainstFloat64Reference) {
  manual_seed(7);
  Params p = make_params(2, 40, 4, 16, DType::F64);
  Tensor shifted = p.x.detach().clone();
  for (double* v = shifted.data<double>(); v != shifted.data<double>() + shifted.numel(); ++v) *v += 1000.0;
  p.x = shifted.set_requires_grad();
  const Tensor idx = points::knn(p.x.detach(), 6);
  Params f;
  f.x = p.x.detach().to(DType::F32).set_requires_grad();
  f.weight = p.weight.detach().to(DType::F32).set_requires_grad();
  f.gamma = p.gamma.detach().to(DType::F32).set_requires_grad();
  f.beta = p.beta.detach().to(DType::F32).set_requires_grad();
  f.rm = p.rm.to(DType::F32);
  f.rv = p.rv.to(DType::F32);
  Params r = copy(p);
  const Tensor out_f = fused(f, idx, true, 0.1), out_r = reference(r, idx, true, 0.1);
  EXPECT_LE(max_rel(out_f, out_r), 1e-3) << "output";
  const Tensor seed = Tensor::uniform(out_r.shape(), -1, 1, DType::F64);
  out_f.backward(seed.to(DType::F32));
  out_r.backward(seed);
  EXPECT_LE(max_rel(f.rm, r.rm), 1e-4) << "running_mean";
  EXPECT_LE(max_rel(f.rv, r.rv), 1e-3) << "running_var";
  // dW sums g * x over x ~ 1000 (float32 spacing 6e-5): the loosest by nature.
  EXPECT_LE(max_rel(f.weight.grad(), r.weight.grad()), 5e-2) << "grad weight";
  EXPECT_LE(max_rel(f.x.grad(), r.x.grad()), 1e-2) << "grad x";
}
