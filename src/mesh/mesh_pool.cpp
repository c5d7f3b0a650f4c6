// mesh_pool: priorities, the per-mesh collapse levels in parallel, and the
// pooled features as group means through ops::MeshEdgeMap.
#include "geograd/mesh/mesh_pool.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "geograd/core/parallel.h"
#include "mesh_collapse.h"

namespace geograd::mesh {
namespace {

// Edge ids by ascending (squared L2 norm of the features, id): the order the
// reference's heap pops them in, since its keys never change.
template <class T>
std::vector<int32_t> priority_order(const T* x, int64_t edges, int64_t C, const MeshTopology& t) {
  std::vector<double> key(static_cast<size_t>(edges));
  for (int64_t e = 0; e < edges; ++e) {
    double s = 0;
    for (int64_t c = 0; c < C; ++c) s += static_cast<double>(x[e * C + c]) * static_cast<double>(x[e * C + c]);
    GEOGRAD_CHECK(std::isfinite(s), "mesh_pool: mesh '", t.source, "': edge ", e, " has non-finite features");
    key[e] = s;
  }
  std::vector<int32_t> order(static_cast<size_t>(edges));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int32_t a, int32_t b) { return key[a] < key[b] || (key[a] == key[b] && a < b); });
  return order;
}

EdgeMap groups_map(const PoolHistory& h) {
  EdgeMap m;
  m.input_rows = h.edges_before;
  m.offset = h.group_offset;
  m.index = h.group_index;
  m.weight.assign(h.group_index.size(), 1.0);
  return m;
}

}  // namespace

EdgeMap group_mean_map(const PoolHistory& h) {
  EdgeMap m = groups_map(h);
  for (int64_t i = 0; i < m.output_rows(); ++i)
    for (int32_t k = m.offset[i]; k < m.offset[i + 1]; ++k) m.weight[k] = 1.0 / (m.offset[i + 1] - m.offset[i]);
  return m;
}

EdgeMap unpool_map(const PoolHistory& h) {
  EdgeMap m = groups_map(h).transposed();
  for (int64_t j = 0; j < m.output_rows(); ++j)
    for (int32_t k = m.offset[j]; k < m.offset[j + 1]; ++k) m.weight[k] = 1.0 / h.occurrences[j];
  return m;
}

PoolResult mesh_pool(const Tensor& x, const std::vector<MeshTopology>& meshes, int64_t target,
                     const PoolOptions& options) {
  GEOGRAD_CHECK_SHAPE(x.dim() == 3 && is_floating(x.dtype()), "mesh_pool: x must be a float (B, E, C) tensor, got ",
                      x.shape().str(), " ", dtype_name(x.dtype()));
  const int64_t B = x.size(0), E = x.size(1), C = x.size(2);
  GEOGRAD_CHECK_SHAPE(static_cast<int64_t>(meshes.size()) == B, "mesh_pool: ", meshes.size(),
                      " meshes for features of a batch of ", B);
  GEOGRAD_CHECK(target >= 1, "mesh_pool: the target edge count must be positive, got ", target);
  for (const MeshTopology& t : meshes)
    GEOGRAD_CHECK_SHAPE(t.num_edges() <= E, "mesh_pool: mesh '", t.source, "' has ", t.num_edges(),
                        " edges but x has only ", E, " rows");
  PoolResult r;
  r.meshes.resize(static_cast<size_t>(B));
  r.history.resize(static_cast<size_t>(B));
  auto maps = std::make_shared<EdgeMaps>(static_cast<size_t>(B));
  dispatch_floating(x.dtype(), "mesh_pool", [&](auto zero) {
    using T = decltype(zero);
    const T* px = x.data<T>();
    parallel_for_each(B, [&](int64_t b) {
      const MeshTopology& in = meshes[b];
      const std::vector<int32_t> order = priority_order(px + b * E * C, in.num_edges(), C, in);
      detail::PooledMesh p = detail::pool_one_mesh(in, order, target, options.mode, b);
      (*maps)[b] = group_mean_map(p.history);
      r.meshes[b] = std::move(p.mesh);
      r.history[b] = std::make_shared<const PoolHistory>(std::move(p.history));
    });
  });
  r.x = mesh_edge_map(x, std::move(maps), target);
  return r;
}

}  // namespace geograd::mesh
