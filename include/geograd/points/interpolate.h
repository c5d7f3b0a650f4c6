#pragma once
// PointNet++ feature propagation: features known on a coarse cloud are carried to
// a finer one by inverse squared distance weighting of the 3 nearest coarse points.
#include <vector>

#include "geograd/points/op_registry.h"
#include "geograd/points/knn.h"

namespace geograd {
namespace ops {

// features: (B, m, C), index: int32 (B, n, K) rows of features, weight: (B, n, K)
// -> (B, n, C), out[b, i] = sum_k weight[b, i, k] * features[b, index[b, i, k]].
// Differentiable in features only (the weights come from distances of points
// that carry no gradient in PointNet++): backward scatters g * w back through
// the CSR reverse index of `index`, summed in ascending (i, k), so it is
// deterministic and free of atomics.
struct Interpolate {
  static constexpr const char* name = "interpolate";
  Tensor index, weight;
  int64_t m = 0;
  Tensor forward(const Tensor& features, const Tensor& index, const Tensor& weight);
  std::vector<Tensor> backward(const Tensor& g, Needs n);
};

}  // namespace ops

namespace points {

// unknown: (B, n, 3), known: (B, m, 3) -> the min(3, m) nearest known points of
// every unknown point with squared distances (a cloud of fewer than 3 points
// uses what it has).
KnnResult three_nn(const Tensor& unknown, const Tensor& known);

// w_k = (1 / max(d2_k, 1e-10)) / sum_j (1 / max(d2_j, 1e-10)), same shape as sqdist.
Tensor inverse_distance_weights(const Tensor& sqdist);

inline Tensor interpolate(const Tensor& features, const Tensor& index, const Tensor& weight) {
  return record(ops::Interpolate{}, features, index, weight);
}

// The whole step: features (B, m, C) on `known` to (B, n, C) on `unknown`.
Tensor three_interpolate(const Tensor& unknown, const Tensor& known, const Tensor& features);

}  // namespace points
}  // namespace geograd
