#pragma once
// Finite-difference gradient check (float64, central differences).
//
// The function's output is reduced to a scalar with fixed random weights w, so
// every output element takes part: L = sum(w * f(inputs)). Each input element that
// requires grad is perturbed by +-eps and (L+ - L-) / 2eps is compared with the
// analytic gradient from backward(). Inputs should sit away from kinks (relu at 0,
// ties in max); the test cases choose them so, or mark a case as non-smooth.
#include <functional>
#include <string>
#include <vector>

#include "geograd/tensor/tensor.h"

namespace geograd {

struct GradcheckOptions {
  double eps = 1e-6;
  double atol = 1e-6;
  double rtol = 1e-4;
};

struct GradcheckResult {
  bool ok = true;
  double max_abs_error = 0;
  std::string message;  // first mismatch: input, element, analytic, numeric
};

using GradcheckFn = std::function<Tensor(const std::vector<Tensor>&)>;

// inputs: float64 tensors; those with requires_grad are checked.
GradcheckResult gradcheck(const GradcheckFn& f, const std::vector<Tensor>& inputs,
                          const GradcheckOptions& options = {});

}  // namespace geograd
