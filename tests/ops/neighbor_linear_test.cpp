// gather_linear against the unfused index_select + reshape + linear, -1 entries,
// determinism, and errors.
#include <gtest/gtest.h>

#include <cstring>

#include "geograd/core/parallel.h"
#include "geograd/core/random.h"
#include "geograd/ops/ops.h"

using namespace geograd;

namespace {
struct Problem {
  Tensor x, nbr, w, b, seed;
};

// Sizes large enough for several row blocks in both passes; ~10% of entries -1.
Problem make_problem(int64_t N, int64_t M, int64_t K, int64_t C, int64_t Cout, DType dt) {
  manual_seed(8);
  Rng rng(21);
  std::vector<int32_t> idx(M * K);
  for (auto& i : idx) i = rng.below(10) == 0 ? -1 : static_cast<int32_t>(rng.below(N));
  Problem p;
  p.x = Tensor::normal({N, C}, 0, 1, dt).set_requires_grad();
  p.nbr = Tensor::from_vector(idx, {M, K});
  p.w = Tensor::normal({Cout, K * C}, 0, 0.2, dt).set_requires_grad();
  p.b = Tensor::normal({Cout}, 0, 0.2, dt).set_requires_grad();
  p.seed = Tensor::normal({M, Cout}, 0, 1, dt);
  return p;
}

// The unfused version: -1 reads an appended zero row.
Tensor unfused(const Problem& p) {
  const int64_t N = p.x.size(0), C = p.x.size(1), M = p.nbr.size(0), K = p.nbr.size(1);
  std::vector<int32_t> flat = p.nbr.to_vector<int32_t>();
  for (auto& i : flat) i = i < 0 ? static_cast<int32_t>(N) : i;
  const Tensor padded = concat({p.x, Tensor::zeros({1, C}, p.x.dtype())}, 0);
  return linear(reshape(index_select(padded, 0, Tensor::from_vector(flat, {M * K})), {M, K * C}), p.w, p.b);
}

struct Result {
  Tensor y, gx, gw, gb;
};

template <class F>
Result run(Problem& p, const F& f) {
  for (Tensor* t : {&p.x, &p.w, &p.b}) t->zero_grad();
  Tensor y = f(p);
  y.backward(p.seed);
  return {y.detach(), p.x.grad(), p.w.grad(), p.b.grad()};
}

Result fused_run(Problem& p) {
  return run(p, [](const Problem& q) { return gather_linear(q.x, q.nbr, q.w, q.b); });
}

void expect_near(const Tensor& a, const Tensor& b, double tol) {
  ASSERT_EQ(a.shape(), b.shape());
  const auto av = a.to(DType::F64).to_vector<double>(), bv = b.to(DType::F64).to_vector<double>();
  for (size_t i = 0; i < av.size(); ++i) ASSERT_NEAR(av[i], bv[i], tol) << "element " << i;
}

bool bitwise_equal(const Tensor& a, const Tensor& b) { return std::memcmp(a.raw_data(), b.raw_data(), a.nbytes()) == 0; }
}  // namespace

TEST(GatherLinear, EqualsIndexSelectReshapeLinear) {
  // Odd widths (partial SIMD vectors), then whole and partial 64-column panels;
  // M > 2048: the weight gradient sums two chunks.
  for (auto [C, Cout] : {std::pair<int64_t, int64_t>{5, 7}, {64, 80}})
  for (DType dt : {DType::F64, DType::F32}) {
    SCOPED_TRACE(testing::Message() << "C " << C << " Cout " << Cout << " " << dtype_name(dt));
    Problem p = make_problem(2500, 3000, 4, C, Cout, dt);
    const Result f = fused_run(p);
    const Result u = run(p, unfused);
    const double tol = dt == DType::F64 ? 1e-11 : 1e-3;
    expect_near(f.y, u.y, tol);
    expect_near(f.gx, u.gx, tol);
    expect_near(f.gw, u.gw, tol * 10);
    expect_near(f.gb, u.gb, tol * 10);
  }
}

TEST(GatherLinear, MinusOneReadsZeros) {
  const Tensor x = Tensor::from_vector<double>({1, 2, 3, 4}, {2, 2});
  const Tensor nbr = Tensor::from_vector<int32_t>({-1, -1, 1, -1}, {2, 2});
  const Tensor w = Tensor::from_vector<double>({1, 10, 100, 1000}, {1, 4});
  const Tensor b = Tensor::from_vector<double>({0.5}, {1});
  // Row 0 reads only zeros -> bias; row 1 reads x[1] = (3, 4) as neighbour 0.
  EXPECT_EQ(gather_linear(x, nbr, w, b).to_vector<double>(), (std::vector<double>{0.5, 0.5 + 3 + 40}));
  EXPECT_EQ(gather_linear(x, nbr, w).to_vector<double>(), (std::vector<double>{0, 43}));
}

TEST(GatherLinear, DeterministicAndBlockedIndependentlyOfThreads) {
  Problem p = make_problem(3000, 3000, 5, 16, 16, DType::F32);
  const int saved = num_threads();
  set_num_threads(2);
  const Result a = fused_run(p), b = fused_run(p);
  set_num_threads(1);
  const Result c = fused_run(p);
  set_num_threads(saved);
  for (auto [x, y] : {std::pair{a.y, b.y}, {a.gx, b.gx}, {a.gw, b.gw}, {a.gb, b.gb}})
    EXPECT_TRUE(bitwise_equal(x, y)) << "same thread count must give the same bits";
  // Fixed row blocks, fixed weight-gradient chunks summed in order: the same bits on any thread count.
  for (auto [x, y] : {std::pair{a.y, c.y}, {a.gx, c.gx}, {a.gw, c.gw}, {a.gb, c.gb}})
    EXPECT_TRUE(bitwise_equal(x, y)) << "1 and 2 threads must give the same bits";
}

TEST(GatherLinear, ClearErrors) {
  const Tensor x = Tensor::zeros({4, 3}), w = Tensor::zeros({2, 6});
  try {
    gather_linear(x, Tensor::from_vector<int32_t>({0, 4}, {1, 2}), w);
    FAIL() << "expected a ShapeError";
  } catch (const ShapeError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("gather_linear"), std::string::npos) << m;
    EXPECT_NE(m.find("index 4"), std::string::npos) << m;
  }
  EXPECT_THROW(gather_linear(x, Tensor::from_vector<int32_t>({0, -2}, {1, 2}), w), ShapeError);
  EXPECT_THROW(gather_linear(x, Tensor::from_vector<int32_t>({0, 1, 2}, {1, 3}), w), ShapeError);
  EXPECT_THROW(gather_linear(x, Tensor::from_vector<int32_t>({0, 1}, {1, 2}), w, Tensor::zeros({3})), ShapeError);
  EXPECT_THROW(gather_linear(x, Tensor::zeros({1, 2}), w), ShapeError);
}

TEST(GatherLinear, EmptyAndAllMissingInputs) {
  // No output rows: an empty result and zero gradients.
  Tensor x = Tensor::normal({3, 4}, 0, 1).set_requires_grad(), w = Tensor::normal({5, 8}, 0, 1).set_requires_grad();
  const Tensor none = gather_linear(x, Tensor::empty({0, 2}, DType::I32), w);
  EXPECT_EQ(none.shape(), Shape({0, 5}));
  sum(none).backward();
  EXPECT_EQ(sum(abs(x.grad())).item(), 0.0);
  EXPECT_EQ(sum(abs(w.grad())).item(), 0.0);
  // Every neighbour missing: the bias alone, and no gradient reaches x or W.
  x.zero_grad(), w.zero_grad();
  const Tensor b = Tensor::normal({5}, 0, 1);
  const Tensor y = gather_linear(x, Tensor::full({7, 2}, -1, DType::I32), w, b);
  for (int64_t r = 0; r < 7; ++r)
    for (int64_t o = 0; o < 5; ++o) EXPECT_EQ(y.to_vector<float>()[r * 5 + o], b.to_vector<float>()[o]);
  sum(y).backward();
  EXPECT_EQ(sum(abs(x.grad())).item(), 0.0);
  EXPECT_EQ(sum(abs(w.grad())).item(), 0.0);
}
