// Reductions over a middle dimension (x (outer, R, inner) reducing R) take a
// row-streaming path; these tests hold it to the bits of the general path, which
// the same reduction over a permuted tensor (the reduced dim last) takes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "geograd/core/random.h"
#include "geograd/ops/reduce.h"
#include "geograd/ops/shape.h"

using namespace geograd;

namespace {

Tensor random_tensor(const Shape& shape, uint64_t seed, DType dtype) {
  Rng rng(seed);
  Tensor t = Tensor::empty(shape, DType::F64);
  for (int64_t i = 0; i < t.numel(); ++i) t.data<double>()[i] = std::round(rng.uniform(-4, 4) * 4) / 4;  // many ties
  return t.to(dtype);
}

bool same_bits(const Tensor& a, const Tensor& b) {
  return a.shape() == b.shape() && std::memcmp(a.raw_data(), b.raw_data(), a.nbytes()) == 0;
}

}  // namespace

TEST(Reduce, MiddleDimensionMatchesGeneralPathBitForBit) {
  for (DType dt : {DType::F32, DType::F64}) {
    // (B, N, C): 300 channels spans two inner chunks.
    Tensor x = random_tensor({3, 257, 300}, 5, dt).set_requires_grad();
    auto last = [&] { return permute(x, {0, 2, 1}); };  // (B, C, N): the reduced dim is last
    EXPECT_TRUE(same_bits(sum(x, {1}), sum(last(), {2}))) << dtype_name(dt);
    for (bool is_max : {true, false}) {
      Tensor xt = last();
      Tensor a = is_max ? max(x, {1}) : min(x, {1});
      Tensor b = is_max ? max(xt, {2}) : min(xt, {2});
      ASSERT_TRUE(same_bits(a, b)) << dtype_name(dt);
      // The gradient goes to the same (first) winner among the ties.
      Tensor seed = random_tensor(a.shape(), 6, dt);
      a.backward(seed);
      const Tensor ga = x.grad().clone();
      x.zero_grad();
      b.backward(seed);
      EXPECT_TRUE(same_bits(ga, x.grad())) << dtype_name(dt) << (is_max ? " max" : " min");
      x.zero_grad();
    }
  }
}

TEST(Reduce, MiddleDimensionKeepsFirstWinnerAndNaN) {
  // x (1, 3, 2): column 0 ties between rows 0 and 2, column 1 has a NaN in row 1.
  Tensor x = Tensor::from_vector<float>({5, 1, 2, NAN, 5, 7}, Shape{1, 3, 2}).set_requires_grad();
  Tensor m = max(x, {1});
  EXPECT_EQ(m.data<float>()[0], 5);
  EXPECT_TRUE(std::isnan(m.data<float>()[1]));
  m.backward(Tensor::ones(m.shape()));
  EXPECT_EQ(x.grad().to_vector<float>(), (std::vector<float>{1, 0, 0, 1, 0, 0}));
}
