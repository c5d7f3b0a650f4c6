#pragma once
// One mesh's DiffusionNet operators as the network uses them: the eigenbasis and
// mass as tensors of the model's dtype, the gradient operators as CSR matrices.
#include <memory>

#include "geograd/spectral/operators.h"
#include "geograd/spectral/sparse_product.h"
#include "geograd/spectral/spectral_diffusion.h"

namespace geograd::spectral {

struct OperatorTensors {
  SpectralBasis basis;
  std::shared_ptr<const SparseOperator> grad_x, grad_y;
  int64_t num_vertices() const { return basis.mass.defined() ? basis.mass.size(0) : 0; }
};

OperatorTensors operator_tensors(const Operators& ops, DType dtype);

}  // namespace geograd::spectral
