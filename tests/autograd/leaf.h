#pragma once
// A float64 leaf tensor that takes gradients, for the engine's tests.
#include <vector>

#include "geograd/tensor/tensor.h"

namespace geograd::testing {

inline Tensor leaf(std::vector<double> v, Shape s) {
  Tensor t = Tensor::from_vector(v, s);
  t.set_requires_grad();
  return t;
}

}  // namespace geograd::testing
