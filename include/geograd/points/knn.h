#pragma once
// k-nearest-neighbour search on point clouds and feature sets (no gradient: the
// indices are integers; gradients flow through whatever is gathered with them).
//
// Semantics, identical for both backends:
//   - squared Euclidean distances, computed directly as sum_c (q_c - p_c)^2 in the
//     input dtype, so both backends return bitwise-identical sqdist;
//   - nearest first, ties broken by the smaller point index;
//   - a query equal to a point finds it at distance 0: self is included (DGCNN).
// Backends: a FLANN kd-tree (exact: single-leaf tree, unlimited checks) for
// low-dimensional clouds, and a brute force through one GEMM per block of queries
// (the Gram trick |q|^2 - 2 q.p + |p|^2) for feature space. The Gram distances
// only preselect candidates: every point whose Gram distance is within the
// rounding bound of the k-th is re-scored directly, so rounding cannot lose a
// neighbour (or self) nor reorder ties.
// Shapes: points (B, N, C) or (N, C), float32 or float64; queries (B, M, C) or
// (M, C) with the same rank, B and C. Results keep the input rank: (B, M, k) or (M, k).
#include <cstdint>

#include "geograd/tensor/tensor.h"

namespace geograd::points {

enum class KnnMethod { automatic, kd_tree, brute_force };

struct KnnResult {
  Tensor index;   // int32 (B, M, k)
  Tensor sqdist;  // (B, M, k), dtype of the input
};

KnnResult knn_search(const Tensor& queries, const Tensor& points, int k, KnnMethod method = KnnMethod::automatic);

// queries = points; the index table only (B, N, k) / (N, k).
Tensor knn(const Tensor& points, int k, KnnMethod method = KnnMethod::automatic);

// The backend `automatic` uses for n points of c channels (see knn.cpp for the
// measured crossover).
KnnMethod choose_knn_method(int64_t n, int64_t c);

// All points with squared distance < radius^2, nearest first (ties by index), at
// most max_neighbors of them: int32 (B, M, max_neighbors) / (M, max_neighbors),
// padded with -1. kd-tree (FLANN radius search) for 3-D under `automatic`, brute
// force otherwise.
Tensor radius_search(const Tensor& queries, const Tensor& points, double radius, int max_neighbors,
                     KnnMethod method = KnnMethod::automatic);

}  // namespace geograd::points
