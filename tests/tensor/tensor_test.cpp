#include <gtest/gtest.h>

#include <sys/resource.h>

#include "geograd/core/parallel.h"
#include "geograd/core/random.h"
#include "geograd/ops/ops.h"
#include "geograd/tensor/allocator.h"

using namespace geograd;

TEST(Shape, BroadcastRules) {
  EXPECT_EQ(broadcast_shapes({2, 1, 4}, {3, 1}, "t"), (Shape{2, 3, 4}));
  EXPECT_EQ(broadcast_shapes({}, {5}, "t"), (Shape{5}));
  EXPECT_THROW(broadcast_shapes({2, 3}, {4}, "t"), ShapeError);
}

TEST(Shape, RankAboveSixIsRefused) {
  EXPECT_THROW((Shape{1, 1, 1, 1, 1, 1, 1}), ShapeError);
}

TEST(Tensor, TypedAccessChecksDtype) {
  Tensor t = Tensor::zeros({2}, DType::F32);
  EXPECT_NO_THROW(t.data<float>());
  EXPECT_THROW(t.data<double>(), ShapeError);
}

TEST(Tensor, ReshapeSharesStoragePermuteCopies) {
  Tensor t = Tensor::arange(6, DType::F32);
  Tensor r = reshape(t, {2, 3});
  EXPECT_EQ(r.raw_data(), t.raw_data());
  Tensor p = transpose(r, 0, 1);
  EXPECT_EQ(p.shape(), (Shape{3, 2}));
  EXPECT_EQ(p.to_vector<float>(), (std::vector<float>{0, 3, 1, 4, 2, 5}));
}

TEST(Tensor, BroadcastArithmetic) {
  Tensor a = Tensor::from_vector<float>({1, 2, 3, 4, 5, 6}, {2, 3});
  Tensor b = Tensor::from_vector<float>({10, 20, 30}, {3});
  EXPECT_EQ((a + b).to_vector<float>(), (std::vector<float>{11, 22, 33, 14, 25, 36}));
  Tensor c = Tensor::from_vector<float>({100, 200}, {2, 1});
  EXPECT_EQ((a * c).to_vector<float>(), (std::vector<float>{100, 200, 300, 800, 1000, 1200}));
}

TEST(Tensor, MatmulMatchesNaiveProduct) {
  manual_seed(3);
  Tensor a = Tensor::uniform({37, 19}, -1, 1, DType::F64);
  Tensor b = Tensor::uniform({19, 23}, -1, 1, DType::F64);
  Tensor c = matmul(a, b);
  for (int i = 0; i < 37; ++i)
    for (int j = 0; j < 23; ++j) {
      double s = 0;
      for (int k = 0; k < 19; ++k) s += a.data<double>()[i * 19 + k] * b.data<double>()[k * 23 + j];
      ASSERT_NEAR(c.data<double>()[i * 23 + j], s, 1e-12);
    }
}

TEST(Random, ReproducibleAndInRange) {
  Rng a(7), b(7);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.next(), b.next());
  Rng r(1);
  double mean = 0, sq = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    const double z = r.normal();
    mean += z, sq += z * z;
  }
  EXPECT_NEAR(mean / n, 0.0, 0.01);
  EXPECT_NEAR(sq / n, 1.0, 0.01);
  std::vector<int> p = r.permutation(100);
  std::sort(p.begin(), p.end());
  for (int i = 0; i < 100; ++i) EXPECT_EQ(p[i], i);
}

TEST(Allocator, SteadyStateReusesBlocks) {
  for (int i = 0; i < 3; ++i) Tensor::zeros({1000, 1000});
  const AllocatorStats before = allocator_stats();
  for (int i = 0; i < 10; ++i) Tensor::zeros({1000, 1000});
  const AllocatorStats after = allocator_stats();
  EXPECT_EQ(after.system_allocs, before.system_allocs);
  EXPECT_GE(after.cache_hits - before.cache_hits, 10);
}

TEST(Allocator, BuffersAre64ByteAligned) {
  for (int n : {1, 3, 17, 1000, 123457}) {
    Tensor t = Tensor::empty({n});
    EXPECT_EQ(reinterpret_cast<uintptr_t>(t.raw_data()) % 64, 0u);
  }
}

TEST(Parallel, ResultsDoNotDependOnThreadCount) {
  manual_seed(11);
  Tensor x = Tensor::uniform({513, 257}, -1, 1);
  Tensor w = Tensor::uniform({129, 257}, -1, 1);
  const int saved = num_threads();
  set_num_threads(1);
  Tensor s1 = sum(relu(linear(x, w)), {0});
  set_num_threads(2);
  Tensor s2 = sum(relu(linear(x, w)), {0});
  set_num_threads(saved);
  // Sum is per-output serial, so this must hold bit for bit.
  EXPECT_EQ(0, std::memcmp(s1.raw_data(), s2.raw_data(), s1.nbytes()));
}

TEST(Allocator, ALimitBoundsWhatMayBeAllocatedWhileItLasts) {
  {
    const AllocationLimit limit(1 << 20);
    const Tensor small = Tensor::zeros({1000});  // 4 KB: inside
    EXPECT_THROW(Tensor::zeros({1 << 20}), Error);  // 4 MB: past it
    const Tensor again = Tensor::zeros({1000});   // the refused one took nothing
    try {
      Tensor::zeros({1 << 20});
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("allocation limit"), std::string::npos) << e.what();
    }
  }
  const Tensor big = Tensor::zeros({1 << 20});  // no limit once it is gone
  EXPECT_EQ(big.numel(), 1 << 20);
}

TEST(Allocator, WhatTheSystemRefusesIsAnErrorNotBadAlloc) {
  EXPECT_THROW(Tensor::empty({int64_t{1} << 60}), Error);
}
