#pragma once
// Inverted dropout. The keep mask comes from counter-based draws
// (hash_draw(seed, element index)) with one seed taken from global_rng() per
// call, so it is the same for every thread count and reproducible from
// manual_seed().
#include <vector>

#include "geograd/ops/record.h"

namespace geograd {
namespace ops {

// x: any shape -> same shape; each element is zeroed with probability p, the
// rest are scaled by 1 / (1 - p).
struct Dropout {
  static constexpr const char* name = "dropout";
  double p = 0.5;
  uint64_t seed = 0;
  Tensor mask;  // 0 or 1 / (1 - p), x's shape and dtype
  Tensor forward(const Tensor& x);
  std::vector<Tensor> backward(const Tensor& g, Needs n);
};

}  // namespace ops

// Identity (x itself, no node) when !training or p == 0.
Tensor dropout(const Tensor& x, double p, bool training);

}  // namespace geograd
