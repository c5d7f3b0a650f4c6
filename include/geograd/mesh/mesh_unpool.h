#pragma once
// MeshUnpool (the reference's mesh_unpool.py): back to the finer level one
// pooling came from.
// Features: f_old = f_new · (groups / occurrences), the reference's weights
// exactly: an edge that survived the pool gets its pooled value back (weight 1);
// an edge j the pool removed gets sum over the survivors i whose group holds j
// of f_i / occurrences[j], where occurrences are the column sums of the
// unclamped union matrix over all its rows, dead ones included (so its weights
// add up to less than 1). Neighbours: the finer gemm the pool started from. As
// in the reference only the neighbour table comes back; a caller that needs the
// finer MeshTopology itself still holds it (mesh_pool never changes its input).
// Differentiable in x through ops::MeshEdgeMap.
#include <memory>
#include <vector>

#include "geograd/mesh/mesh_pool.h"

namespace geograd::mesh {

struct UnpoolResult {
  Tensor x;     // (B, rows, C)
  Tensor gemm;  // (B, rows, 4) int32, the finer neighbour tables, -1 past a mesh's edges
};

// x: (B, E', C) features at the pooled level (E' >= every history's edges_after);
// history: one record per mesh from mesh_pool; rows: the finer level's row count
// (>= every history's edges_before), e.g. the padded edge count the pool's input had.
UnpoolResult mesh_unpool(const Tensor& x, const std::vector<std::shared_ptr<const PoolHistory>>& history,
                         int64_t rows);

}  // namespace geograd::mesh
