#pragma once
// A constant sparse matrix times per-vertex features, differentiable in the
// features: DiffusionNet's gradient operators applied to every channel at once.
// The matrix is kept with its transpose as CSR rows, so the forward and the
// backward pass are both row-parallel and deterministic (no atomics).
#include <memory>
#include <vector>

#include "geograd/spectral/laplacian.h"
#include "geograd/spectral/op_registry.h"

namespace geograd {
namespace spectral {

struct CsrMatrix {
  int64_t rows = 0, cols = 0;
  std::vector<int32_t> offsets;  // rows + 1
  std::vector<int32_t> columns;  // nnz, ascending within a row
  std::vector<double> values;    // nnz
};

CsrMatrix csr_of(const SparseMatrix& m);
CsrMatrix transposed(const CsrMatrix& m);

struct SparseOperator {
  CsrMatrix matrix, transpose;
};
std::shared_ptr<const SparseOperator> sparse_operator(const SparseMatrix& m);

}  // namespace spectral

namespace ops {

// x: (cols, C) float -> (rows, C), out = A x; backward A^T g.
struct SparseProduct {
  static constexpr const char* name = "sparse_product";
  std::shared_ptr<const spectral::SparseOperator> op;
  Tensor forward(const Tensor& x);
  std::vector<Tensor> backward(const Tensor& g, Needs n);
};

}  // namespace ops

namespace spectral {
inline Tensor sparse_product(std::shared_ptr<const SparseOperator> op, const Tensor& x) {
  ops::SparseProduct p;
  p.op = std::move(op);
  return record(p, x);
}
}  // namespace spectral
}  // namespace geograd
