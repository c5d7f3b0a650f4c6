#pragma once
// Gradient clipping over a list of parameters, as torch.nn.utils does. Parameters
// without a gradient are ignored.
#include <cmath>
#include <vector>

#include "geograd/tensor/tensor.h"

namespace geograd::optim {

// Total p-norm of all gradients taken together (p = INFINITY: largest |g|). If it
// exceeds max_norm, every gradient is scaled by max_norm / (total + 1e-6).
// Returns the total norm before clipping. The sum runs in double over fixed
// chunks, so the result does not depend on the thread count. A non-finite total
// throws when error_if_nonfinite, otherwise the gradients are scaled as torch
// would (and become NaN).
double clip_grad_norm(const std::vector<Tensor>& params, double max_norm, double norm_type = 2.0,
                      bool error_if_nonfinite = false);

// Clamps every gradient element into [-clip_value, clip_value].
void clip_grad_value(const std::vector<Tensor>& params, double clip_value);

}  // namespace geograd::optim
