#pragma once
// softmax and log_softmax along a dim, as composites. The max subtracted for
// stability is taken outside the graph: softmax(x - c) = softmax(x) for any
// constant c, so the gradient stays exact and no arg-max node is recorded.
#include "geograd/autograd/grad_mode.h"
#include "geograd/ops/elementwise.h"
#include "geograd/ops/reduce.h"

namespace geograd {

// max over dim (keepdim), outside the graph.
inline Tensor detached_max(const Tensor& x, int dim) {
  NoGradGuard no_grad;
  return max(x, {dim}, true);
}

// x: any shape -> same shape, entries along `dim` positive and summing to 1.
inline Tensor softmax(const Tensor& x, int dim) {
  Tensor e = exp(x - detached_max(x, dim));
  return e / sum(e, {dim}, true);
}

// x: any shape -> same shape, log of softmax(x, dim) without forming it.
inline Tensor log_softmax(const Tensor& x, int dim) {
  Tensor z = x - detached_max(x, dim);
  return z - log(sum(exp(z), {dim}, true));
}

}  // namespace geograd
