#pragma once
// Reductions over a set of dims, with keepdim. Sum and max/min are primitives;
// mean, var and norm are composites of them.
#include <vector>

#include "geograd/ops/elementwise.h"

namespace geograd {
namespace ops {

// How a reduction walks its input: output element o reads
// input[base[o] + offsets[r]] for r in [0, offsets.size()).
struct ReduceLayout {
  Shape out_shape;   // reduced dims removed (or kept as 1 with keepdim)
  Shape keep_shape;  // reduced dims kept as 1 (for broadcasting the gradient back)
  std::vector<int64_t> base, offsets;
  static ReduceLayout make(const Shape& in, std::vector<int> dims, bool keepdim);
};

// x: any shape; dims empty means all dims.
struct Sum {
  static constexpr const char* name = "sum";
  std::vector<int> dims;
  bool keepdim = false;
  Shape in_shape, keep_shape;
  Tensor forward(const Tensor& x);
  std::vector<Tensor> backward(const Tensor& g, Needs n);
};

// The gradient goes to the first position holding the extreme value (one
// element per output, as torch.max(dim) does).
struct MaxMin {
  static constexpr const char* name = "max_min";
  std::vector<int> dims;
  bool keepdim = false;
  bool is_max = true;
  Shape in_shape;
  std::vector<int64_t> argext;  // flat input index of each output's winner
  Tensor forward(const Tensor& x);
  std::vector<Tensor> backward(const Tensor& g, Needs n);
};

}  // namespace ops

inline Tensor sum(const Tensor& x, std::vector<int> dims = {}, bool keepdim = false) {
  ops::Sum op;
  op.dims = std::move(dims), op.keepdim = keepdim;
  return record(op, x);
}
inline Tensor max(const Tensor& x, std::vector<int> dims = {}, bool keepdim = false) {
  ops::MaxMin op;
  op.dims = std::move(dims), op.keepdim = keepdim;
  return record(op, x);
}
inline Tensor min(const Tensor& x, std::vector<int> dims = {}, bool keepdim = false) {
  ops::MaxMin op;
  op.dims = std::move(dims), op.keepdim = keepdim, op.is_max = false;
  return record(op, x);
}
// Number of elements a reduction over dims combines.
int64_t reduced_count(const Shape& s, const std::vector<int>& dims);

inline Tensor mean(const Tensor& x, std::vector<int> dims = {}, bool keepdim = false) {
  const double n = static_cast<double>(reduced_count(x.shape(), dims));
  return sum(x, std::move(dims), keepdim) * (1.0 / n);
}
// Variance; unbiased divides by n - 1 (torch's default), otherwise by n.
inline Tensor var(const Tensor& x, std::vector<int> dims = {}, bool keepdim = false, bool unbiased = true) {
  const double n = static_cast<double>(reduced_count(x.shape(), dims));
  Tensor centred = x - mean(x, dims, true);
  return sum(square(centred), std::move(dims), keepdim) * (1.0 / (unbiased ? n - 1 : n));
}
// Euclidean (p = 2) norm over dims.
inline Tensor norm(const Tensor& x, std::vector<int> dims = {}, bool keepdim = false) {
  return sqrt(sum(square(x), std::move(dims), keepdim));
}

}  // namespace geograd
