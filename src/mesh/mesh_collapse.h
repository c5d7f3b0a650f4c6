#pragma once
// Internal to mesh_pool: one pooling level of one mesh (the collapse loop, the
// validity checks, the union bookkeeping and the final compaction).
#include <cstdint>
#include <vector>

#include "geograd/mesh/mesh_pool.h"

namespace geograd::mesh::detail {

struct PooledMesh {
  MeshTopology mesh;
  PoolHistory history;
};

// Pools `in` until it has at most `target` edges, trying its edges in `order`
// (every edge id once, by ascending priority). Throws geograd::Error naming the
// mesh (and batch entry) if the order runs out first.
PooledMesh pool_one_mesh(const MeshTopology& in, const std::vector<int32_t>& order, int64_t target, PoolMode mode,
                         int64_t batch_entry);

}  // namespace geograd::mesh::detail
