#pragma once
// Shape ops: reshape (no copy), permute, concat and slice (copies). transpose,
// stack, unsqueeze and squeeze are composites.
#include <vector>

#include "geograd/ops/record.h"
#include "geograd/tensor/kernels.h"

namespace geograd {
namespace ops {

// x: any shape -> `shape` with the same numel; one entry may be -1 (inferred).
struct Reshape {
  static constexpr const char* name = "reshape";
  std::vector<int64_t> shape;
  Shape in_shape;
  Tensor forward(const Tensor& x);
  std::vector<Tensor> backward(const Tensor& g, Needs) { return {g.view_as_shape(in_shape)}; }
};

// out.shape[i] = x.shape[perm[i]]
struct Permute {
  static constexpr const char* name = "permute";
  std::vector<int> perm;
  Tensor forward(const Tensor& x) { return kernels::permute_copy(x, perm); }
  std::vector<Tensor> backward(const Tensor& g, Needs);
};

// xs: tensors equal in every dim but `dim`.
struct Concat {
  static constexpr const char* name = "concat";
  int dim = 0;
  std::vector<int64_t> sizes;
  Tensor forward(const std::vector<Tensor>& xs);
  std::vector<Tensor> backward(const Tensor& g, Needs n);
};

// x[..., start:end:step, ...] along `dim` (Python semantics for negative start/end).
struct Slice {
  static constexpr const char* name = "slice";
  int dim = 0;
  int64_t start = 0, end = 0, step = 1;
  Shape in_shape;
  Tensor forward(const Tensor& x);
  std::vector<Tensor> backward(const Tensor& g, Needs);
};

}  // namespace ops

inline Tensor reshape(const Tensor& x, std::vector<int64_t> shape) {
  ops::Reshape op;
  op.shape = std::move(shape);
  return record(op, x);
}
inline Tensor permute(const Tensor& x, std::vector<int> perm) {
  ops::Permute op;
  op.perm = std::move(perm);
  return record(op, x);
}
Tensor transpose(const Tensor& x, int d0, int d1);
inline Tensor concat(const std::vector<Tensor>& xs, int dim) {
  ops::Concat op;
  op.dim = dim;
  return record_list(op, xs);
}
inline Tensor slice(const Tensor& x, int dim, int64_t start, int64_t end, int64_t step = 1) {
  ops::Slice op;
  op.dim = dim, op.start = start, op.end = end, op.step = step;
  return record(op, x);
}
Tensor unsqueeze(const Tensor& x, int dim);
Tensor squeeze(const Tensor& x, int dim);
// New dim `dim` holding the inputs in order.
Tensor stack(const std::vector<Tensor>& xs, int dim);

}  // namespace geograd
