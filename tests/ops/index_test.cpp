// index_select / gather / scatter_* / where: values, determinism across thread
// counts, and errors for bad indices.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "geograd/core/parallel.h"
#include "geograd/core/random.h"
#include "geograd/ops/ops.h"

using namespace geograd;

namespace {
Tensor ints(const std::vector<int32_t>& v, const Shape& s) { return Tensor::from_vector(v, s); }
Tensor reals(const std::vector<double>& v, const Shape& s) { return Tensor::from_vector(v, s); }

bool bitwise_equal(const Tensor& a, const Tensor& b) {
  return a.shape() == b.shape() && a.dtype() == b.dtype() && std::memcmp(a.raw_data(), b.raw_data(), a.nbytes()) == 0;
}

// Runs f with 1 and then 2 threads and restores the thread count.
template <class F>
std::pair<Tensor, Tensor> with_1_and_2_threads(const F& f) {
  const int saved = num_threads();
  set_num_threads(1);
  Tensor a = f();
  set_num_threads(2);
  Tensor b = f();
  set_num_threads(saved);
  return {a, b};
}

Tensor random_index(int64_t n, int64_t bound, uint64_t seed) {
  Rng rng(seed);
  std::vector<int32_t> v(n);
  for (auto& i : v) i = static_cast<int32_t>(rng.below(bound));
  return ints(v, {n});
}

template <class F>
std::string error_of(const F& f) {
  try {
    f();
  } catch (const ShapeError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(IndexSelect, PicksRowsAndColumns) {
  const Tensor x = reals({0, 1, 2, 10, 11, 12, 20, 21, 22}, {3, 3});
  EXPECT_EQ(index_select(x, 0, ints({2, 0, 2}, {3})).to_vector<double>(),
            (std::vector<double>{20, 21, 22, 0, 1, 2, 20, 21, 22}));
  EXPECT_EQ(index_select(x, 1, ints({1}, {1})).to_vector<double>(), (std::vector<double>{1, 11, 21}));
  EXPECT_EQ(index_select(ints({5, 6, 7}, {3}), 0, ints({2, 2}, {2})).to_vector<int32_t>(),
            (std::vector<int32_t>{7, 7}));
}

TEST(IndexSelect, BackwardAddsRepeatedRows) {
  Tensor x = Tensor::zeros({3, 2}, DType::F64).set_requires_grad();
  sum(index_select(x, 0, ints({1, 1, 0, 1}, {4}))).backward();
  EXPECT_EQ(x.grad().to_vector<double>(), (std::vector<double>{1, 1, 3, 3, 0, 0}));
}

TEST(Gather, FollowsTorchSemantics) {
  // torch.gather(x, 1, idx) with x = [[1, 2], [3, 4]], idx = [[0, 0], [1, 0]] -> [[1, 1], [4, 3]]
  const Tensor x = reals({1, 2, 3, 4}, {2, 2});
  EXPECT_EQ(gather(x, 1, ints({0, 0, 1, 0}, {2, 2})).to_vector<double>(), (std::vector<double>{1, 1, 4, 3}));
  // Index smaller than x outside dim: torch.gather(x, 0, [[1]]) -> [[3]]
  EXPECT_EQ(gather(x, 0, ints({1}, {1, 1})).to_vector<double>(), (std::vector<double>{3}));
}

TEST(ScatterAdd, SumsSegmentsAndZeroFillsEmptyOnes) {
  const Tensor src = reals({1, 2, 3, 4, 5, 6, 7, 8}, {4, 2});
  const Tensor out = scatter_add(src, ints({2, 0, 2, 2}, {4}), 4);
  EXPECT_EQ(out.shape(), Shape({4, 2}));
  EXPECT_EQ(out.to_vector<double>(), (std::vector<double>{3, 4, 0, 0, 1 + 5 + 7, 2 + 6 + 8, 0, 0}));
}

TEST(ScatterMean, DividesBySegmentSize) {
  const Tensor src = reals({1, 2, 3, 4, 5, 6, 7, 8}, {4, 2});
  EXPECT_EQ(scatter_mean(src, ints({2, 0, 2, 2}, {4}), 3).to_vector<double>(),
            (std::vector<double>{3, 4, 0, 0, 13.0 / 3, 16.0 / 3}));
  EXPECT_EQ(segment_counts(ints({2, 0, 2, 2}, {4}), 3, DType::I32).to_vector<int32_t>(),
            (std::vector<int32_t>{1, 0, 3}));
}

TEST(ScatterMax, MaxPerSegmentGradientToFirstArgmax) {
  // Segment 0: rows 0, 2 (column 0 ties at 5: the first, row 0, wins); segment 1 empty.
  Tensor src = reals({5, 1, 7, 9, 5, 3}, {3, 2}).set_requires_grad();
  const Tensor idx = ints({0, 2, 0}, {3});
  Tensor out = scatter_max(src, idx, 3);
  EXPECT_EQ(out.to_vector<double>(), (std::vector<double>{5, 3, 0, 0, 7, 9}));
  out.backward(reals({10, 20, 30, 40, 50, 60}, {3, 2}));
  EXPECT_EQ(src.grad().to_vector<double>(), (std::vector<double>{10, 0, 50, 60, 0, 20}));
}

TEST(Scatter, BitwiseEqualForOneAndTwoThreads) {
  manual_seed(3);
  const int64_t n = 60000, c = 8, segments = 50;  // long segments, many threads' worth of rows
  Tensor src = Tensor::normal({n, c}, 0, 1);
  const Tensor idx = random_index(n, segments, 11);
  auto [a, b] = with_1_and_2_threads([&] { return scatter_add(src, idx, segments); });
  EXPECT_TRUE(bitwise_equal(a, b));
  auto [ma, mb] = with_1_and_2_threads([&] { return scatter_max(src, idx, segments); });
  EXPECT_TRUE(bitwise_equal(ma, mb));
  // Backward of index_select and of gather: index-adds into few rows.
  src.set_requires_grad();
  const Tensor g = Tensor::normal({n, c}, 0, 1);
  auto grad_of = [&](auto f) {
    return with_1_and_2_threads([&] {
      src.zero_grad();
      f().backward(g);
      return src.grad().clone();
    });
  };
  const Tensor rows = random_index(n, n, 5);
  auto [ia, ib] = grad_of([&] { return index_select(src, 0, rows); });
  EXPECT_TRUE(bitwise_equal(ia, ib));
  std::vector<int32_t> gidx(n * c);
  Rng rng(9);
  for (auto& i : gidx) i = static_cast<int32_t>(rng.below(100));
  const Tensor gi = ints(gidx, {n, c});
  auto [ga, gb] = grad_of([&] { return gather(src, 0, gi); });
  EXPECT_TRUE(bitwise_equal(ga, gb));
}

TEST(Index, BadIndicesNameTheOpAndTheIndex) {
  const Tensor x = Tensor::zeros({4, 2});
  const std::string e1 = error_of([&] { index_select(x, 0, ints({1, 4}, {2})); });
  EXPECT_NE(e1.find("index_select"), std::string::npos) << e1;
  EXPECT_NE(e1.find("index 4 at flat position 1"), std::string::npos) << e1;
  const std::string e2 = error_of([&] { scatter_add(x, ints({0, -1, 0, 0}, {4}), 2); });
  EXPECT_NE(e2.find("scatter_add"), std::string::npos) << e2;
  EXPECT_NE(e2.find("index -1"), std::string::npos) << e2;
  const std::string e3 = error_of([&] { scatter_max(x, Tensor::zeros({4}), 2); });
  EXPECT_NE(e3.find("must be int32, got float32"), std::string::npos) << e3;
  EXPECT_NE(error_of([&] { scatter_add(x, ints({0, 1}, {2}), 2); }).find("one entry per row"), std::string::npos);
  EXPECT_NE(error_of([&] { gather(x, 1, ints({0, 2}, {1, 2})); }).find("gather"), std::string::npos);
  EXPECT_NE(error_of([&] { gather(x, 0, ints({0}, {1})); }).find("rank"), std::string::npos);
  EXPECT_NE(error_of([&] { index_select(x, 2, ints({0}, {1})); }).find("dim 2 out of range"), std::string::npos);
}

TEST(Where, SelectsWithBroadcastAndKeepsUnselectedNaNOut) {
  Tensor a = reals({1, 2, 3, 4, 5, 6}, {2, 3}).set_requires_grad();
  Tensor b = reals({NAN, -2, -3}, {3}).set_requires_grad();
  const Tensor mask = ints({1, 0, 1, 1, 1, 0}, {2, 3});
  Tensor y = where(mask, a, b);
  const std::vector<double> v = y.to_vector<double>();
  EXPECT_EQ(std::vector<double>(v.begin(), v.end()), (std::vector<double>{1, -2, 3, 4, 5, -3}));
  y.backward(reals({1, 1, 1, 1, 1, 1}, {2, 3}));
  EXPECT_EQ(a.grad().to_vector<double>(), (std::vector<double>{1, 0, 1, 1, 1, 0}));
  EXPECT_EQ(b.grad().to_vector<double>(), (std::vector<double>{0, 1, 1}));
  EXPECT_EQ(masked_fill(reals({1, 2}, {2}), ints({0, 3}, {2}), -1).to_vector<double>(),
            (std::vector<double>{1, -1}));
  EXPECT_NE(error_of([&] { where(ints({1, 0}, {2}), a, b); }).find("do not broadcast to the mask shape"),
            std::string::npos);
}
