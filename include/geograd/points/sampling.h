#pragma once
// PointNet++ sampling and grouping on xyz clouds (indices only, no gradient).
#include <cstdint>

#include "geograd/tensor/tensor.h"

namespace geograd::points {

// xyz: (B, N, 3) float32/float64 -> int32 (B, m). Farthest point sampling seeded
// with index 0: dist[i] = +inf, then each step dist = min(dist, |p - last|^2) and
// the next pick is the argmax (ties: the smallest index). Parallel over B.
// Once every point is picked (m > number of distinct points), the remaining
// picks repeat points already taken (argmax of all-zero distances: index 0 first).
Tensor farthest_point_sample(const Tensor& xyz, int64_t m);

// xyz: (B, N, 3), centers: (B, M, 3) -> int32 (B, M, nsample). For each centre,
// scan the points in index order and take the first nsample with
// |p - c|^2 < radius^2 (not the nearest ones); pad the row with the first one
// found. If none is inside (possible only when the centre is not one of the
// points), the row is the nearest point repeated, so a group is never empty.
Tensor ball_query(const Tensor& xyz, const Tensor& centers, double radius, int nsample);

}  // namespace geograd::points
