#pragma once
// Softmax over each node's incoming edges: the attention normalisation of GAT.
#include <vector>

#include "geograd/graph/csr.h"
#include "geograd/graph/op_registry.h"

namespace geograd {
namespace ops {

// scores: (E) or (E, H), one per entry of `a` (and head) -> the same shape,
// out[e, h] = exp(s[e, h] - m) / sum over the entries e' of e's row of
// exp(s[e', h] - m), m the row's max (subtracted so that exp cannot overflow).
// Backward: s-grad = y * (g - sum over the row of g * y).
struct SegmentSoftmax {
  static constexpr const char* name = "segment_softmax";
  graph::CsrGraph a;
  Tensor out;
  Tensor forward(const Tensor& scores);
  std::vector<Tensor> backward(const Tensor& g, Needs n);
};

}  // namespace ops

namespace graph {

inline Tensor segment_softmax(const CsrGraph& a, const Tensor& scores) {
  return record(ops::SegmentSoftmax{a, Tensor()}, scores);
}

}  // namespace graph
}  // namespace geograd
