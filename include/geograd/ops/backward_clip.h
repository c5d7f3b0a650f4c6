#pragma once
// Gradient stabilisation inside a graph: clip_backward_norm(x, max_norm) is x on the
// way forward; on the way back the gradient reaching x is scaled down to an L2 norm
// (over the whole tensor) of at most max_norm. The differentiable triangulation
// (recon/inclusion_score.h) puts it after each stage, because near-parallel bisectors
// make the power vertices, and so their gradients, blow up. It is deliberately not
// the derivative of the forward: a gradcheck holds only while the norm stays below
// max_norm.
#include <vector>

#include "geograd/ops/record.h"

namespace geograd {
namespace ops {

// x (any shape) -> x; backward: g * min(1, max_norm / |g|), |g| over the whole tensor.
struct ClipBackwardNorm {
  static constexpr const char* name = "clip_backward_norm";
  double max_norm = 0;
  Tensor forward(const Tensor& x);
  std::vector<Tensor> backward(const Tensor& g, Needs n);
};

}  // namespace ops

// max_norm > 0 (infinity: no clipping).
Tensor clip_backward_norm(const Tensor& x, double max_norm);

}  // namespace geograd
