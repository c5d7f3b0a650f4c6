#include "geograd/spectral/operator_tensors.h"

#include <vector>

namespace geograd::spectral {

namespace {
Tensor tensor_of(const double* values, const Shape& shape, DType dtype) {
  return Tensor::from_vector(std::vector<double>(values, values + shape.numel()), shape).to(dtype);
}
}  // namespace

OperatorTensors operator_tensors(const Operators& ops, DType dtype) {
  const int64_t V = ops.mass.size(), K = ops.basis.values.size();
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> evecs = ops.basis.vectors;
  OperatorTensors t;
  t.basis.mass = tensor_of(ops.mass.data(), Shape{V}, dtype);
  t.basis.evals = tensor_of(ops.basis.values.data(), Shape{K}, dtype);
  t.basis.evecs = tensor_of(evecs.data(), Shape{V, K}, dtype);
  t.grad_x = sparse_operator(ops.gradient.x);
  t.grad_y = sparse_operator(ops.gradient.y);
  return t;
}

}  // namespace geograd::spectral
