#pragma once
// Element-wise selection: where(mask, a, b) and its composite masked_fill.
#include <vector>

#include "geograd/ops/record.h"
#include "geograd/tensor/kernels.h"

namespace geograd {
namespace ops {

// mask: (S...) of any dtype (nonzero = take a); a, b: float, broadcastable to S
//   -> (S...). The mask is a constant: it gets no gradient.
struct Where {
  static constexpr const char* name = "where";
  Shape sa, sb;
  Tensor take;  // 1/0 in the output shape and dtype
  Tensor forward(const Tensor& mask, const Tensor& a, const Tensor& b);
  std::vector<Tensor> backward(const Tensor& g, Needs n);
};

}  // namespace ops

inline Tensor where(const Tensor& mask, const Tensor& a, const Tensor& b) {
  return record(ops::Where{}, mask.defined() ? mask.detach() : mask, a, b);
}
// x with `value` wherever mask (same shape as x, any dtype) is nonzero.
Tensor masked_fill(const Tensor& x, const Tensor& mask, double value);

}  // namespace geograd
