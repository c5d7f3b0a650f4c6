#pragma once
// Index ops: index_select, gather (torch.gather), and the segment reductions
// scatter_add / scatter_max / scatter_mean along dim 0. Indices are int32.
//
// Deterministic by construction: every output element of a reduction (forward
// of scatter_*, backward of index_select and gather) is summed by one thread in
// a fixed order, through a CSR reverse index (positions sorted by target), so the
// result is bitwise the same for any thread count and no float atomics are used.
#include <vector>

#include "geograd/ops/record.h"
#include "geograd/tensor/kernels.h"

namespace geograd {
namespace ops {

// x: (..., D, ...) with D at `dim`, idx: (L) int32 in [0, D)
//   -> x's shape with D replaced by L. Backward is an index-add.
struct IndexSelect {
  static constexpr const char* name = "index_select";
  int dim = 0;
  Shape in_shape;
  Tensor idx;
  Tensor forward(const Tensor& x, const Tensor& index);
  std::vector<Tensor> backward(const Tensor& g, Needs n);
};

// x: rank r, idx: int32 rank r with idx.size(d) <= x.size(d) for d != dim
//   -> idx's shape; out[.., i, ..] = x[.., idx[.., i, ..], ..] along dim (torch.gather).
struct Gather {
  static constexpr const char* name = "gather";
  int dim = 0;
  Shape in_shape;
  Tensor idx;
  Tensor forward(const Tensor& x, const Tensor& index);
  std::vector<Tensor> backward(const Tensor& g, Needs n);
};

// src: (N, ...), idx: (N) int32 in [0, dim_size) -> (dim_size, ...):
// out[t] = sum of src[i] with idx[i] == t (0 for an empty segment).
struct ScatterAdd {
  static constexpr const char* name = "scatter_add";
  int64_t dim_size = 0;
  Shape in_shape;
  Tensor idx;
  Tensor forward(const Tensor& src, const Tensor& index);
  std::vector<Tensor> backward(const Tensor& g, Needs n);
};

// src: (N, ...), idx: (N) int32 in [0, dim_size) -> (dim_size, ...): element-wise
// max over each segment, 0 for an empty one. The gradient goes to the first
// arg-max of each output element (NaN wins, as in torch.max).
struct ScatterMax {
  static constexpr const char* name = "scatter_max";
  int64_t dim_size = 0;
  Shape in_shape;
  std::vector<int32_t> argmax;  // source row of each output element, -1 for empty
  Tensor forward(const Tensor& src, const Tensor& index);
  std::vector<Tensor> backward(const Tensor& g, Needs n);
};

}  // namespace ops

inline Tensor index_select(const Tensor& x, int dim, const Tensor& idx) {
  ops::IndexSelect op;
  op.dim = dim;
  return record(op, x, idx);
}
inline Tensor gather(const Tensor& x, int dim, const Tensor& idx) {
  ops::Gather op;
  op.dim = dim;
  return record(op, x, idx);
}
inline Tensor scatter_add(const Tensor& src, const Tensor& idx, int64_t dim_size) {
  ops::ScatterAdd op;
  op.dim_size = dim_size;
  return record(op, src, idx);
}
inline Tensor scatter_max(const Tensor& src, const Tensor& idx, int64_t dim_size) {
  ops::ScatterMax op;
  op.dim_size = dim_size;
  return record(op, src, idx);
}
// Number of entries of idx (int32, in [0, dim_size)) per segment, as a (dim_size)
// tensor of `dtype`; no graph.
Tensor segment_counts(const Tensor& idx, int64_t dim_size, DType dtype);
// Composite: scatter_add divided by the segment sizes (constants); 0 for an
// empty segment.
Tensor scatter_mean(const Tensor& src, const Tensor& idx, int64_t dim_size);

}  // namespace geograd
