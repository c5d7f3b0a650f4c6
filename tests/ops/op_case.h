#pragma once
// Shorthands for the gradcheck case files of the index, where/dropout, norm,
// neighbour and loss ops.
#include <functional>
#include <string>
#include <vector>

#include "ops/gradcheck_cases.h"

namespace geograd::testing {

using Inputs = std::vector<Tensor>;

inline GradCase op_case(std::string op, std::string label, std::function<Inputs()> inputs, GradcheckFn fn,
                        bool composite = false) {
  GradCase c{std::move(op), std::move(label), std::move(inputs), std::move(fn)};
  c.composite = composite;
  return c;
}

inline Tensor ints(const std::vector<int32_t>& v, const Shape& s) { return Tensor::from_vector(v, s); }

// float64 values in [lo, hi) that take no gradient (targets, running stats, masks).
inline Tensor constant(const Shape& s, double lo = -1.0, double hi = 1.0) {
  return Tensor::uniform(s, lo, hi, DType::F64);
}

}  // namespace geograd::testing
