#pragma once
// MeshPool: MeshCNN's edge-collapse pooling (models/layers/mesh_pool.py), per
// mesh and in parallel over the meshes of a batch.
//
// Priority: the squared L2 norm of each edge's input features, smallest first,
// ties to the lower id, computed once (no re-keying); an edge that fails the
// checks is dropped for good. Since the keys never change, the reference's
// heap pops are exactly the edges sorted by (key, id), which is what we walk.
// Keys are summed in double (the reference sums float32), so two keys within
// float32 rounding of each other may come out in the other order.
// Checks, in the reference's order: a boundary anywhere in the 1-ring (a -1
// among the 4 neighbours or in their rows); on side 0 then side 2, removal of a
// valence-3 apex (its 3 edges go, e is re-linked to the two edges beyond, groups
// are united, repeat); the link condition |N(v_a) ∩ N(v_b) \ {v_a, v_b}| == 2.
// Collapse: b and d are deleted, a and c take over their outer faces, groups
// b->a, e->a, d->c, e->c, v_b merges into v_a at the midpoint: -3 edges.
// An unreachable target (every edge tried) is a geograd::Error naming the mesh.
//
// Groups: each surviving edge's group is the set of original edges merged into
// it, transitively (e goes into both a and c). They are kept as sparse rows of
// the reference's union matrix (CSR, memory linear in E, never dense E x E).
// Pooled features are the mean over each group; unpooling (mesh_unpool.h)
// divides by `occurrences`, the column sums of the unclamped union matrix.
#include <memory>
#include <string>
#include <vector>

#include "geograd/mesh/mesh_topology.h"
#include "geograd/mesh/op_registry.h"

namespace geograd::mesh {

// Which of the reference's behaviours to reproduce.
enum class PoolMode {
  // As the reference (the default; needed to pool like pretrained models do):
  // removing a valence-3 triplet leaves its three dead edges in the ve lists, so
  // the link test right after it always fails (the edge loses the triplet but is
  // not collapsed) and later link tests near the removed vertex see it too. When
  // the level ends, stale entries are re-indexed to edge 0 and carried into the
  // next level, where they add edge 0's endpoints to those link tests.
  parity,
  // Dead edges leave the ve lists at once: every link test sees the true 1-ring.
  // And the link condition's boundary half: an interior edge whose endpoints
  // are both on a boundary is not collapsed (it would pinch the mesh).
  exact,
};

struct PoolOptions {
  PoolMode mode = PoolMode::parity;
};

// A constant sparse matrix between the edge rows of one mesh, in CSR form:
// output row r = sum of weight[k] * (input row index[k]) over k in
// [offset[r], offset[r + 1]). Input rows are [0, input_rows).
struct EdgeMap {
  int64_t input_rows = 0;
  std::vector<int32_t> offset{0};
  std::vector<int32_t> index;
  std::vector<double> weight;

  int64_t output_rows() const { return static_cast<int64_t>(offset.size()) - 1; }
  // The transpose: input_rows x output_rows, entries of a row ordered by column.
  EdgeMap transposed() const;
};
using EdgeMaps = std::vector<EdgeMap>;  // one per mesh of a batch

// One pooling level of one mesh, kept for unpooling.
struct PoolHistory {
  std::string source;
  int64_t edges_before = 0, edges_after = 0;
  std::vector<int32_t> gemm_before;    // edges_before x 4, the finer neighbour table
  std::vector<int32_t> kept;           // edges_after: each survivor's id before pooling
  std::vector<int32_t> group_offset;   // edges_after + 1
  std::vector<int32_t> group_index;    // survivor i's group: ascending edge ids before pooling
  std::vector<double> occurrences;     // edges_before: column sums of the unclamped union matrix
  int64_t collapses = 0;               // edges collapsed (each -3 edges)
  int64_t triplet_removals = 0;        // valence-3 vertices removed (each -3 edges)
};

// edges_after x edges_before: survivor i <- mean over its group.
EdgeMap group_mean_map(const PoolHistory& h);
// edges_before x edges_after, the reference's unpooling weights: row j gets
// 1 / occurrences[j] from every survivor whose group holds j (so a survivor gets
// back its own pooled value, weight 1, and a removed edge less than 1 in total).
EdgeMap unpool_map(const PoolHistory& h);

}  // namespace geograd::mesh

namespace geograd {
namespace ops {

// x: (B, N, C) rows of B meshes, channels-last; maps: B maps, map b reading rows
// [0, input_rows) of x[b] (input_rows <= N) -> (B, M, C): out[b] = map_b x[b]
// in its first output_rows rows (<= M), zeros below. The maps are constants.
// Pooling (group means) and unpooling (occurrence weights) are both this op.
struct MeshEdgeMap {
  static constexpr const char* name = "mesh_edge_map";
  std::shared_ptr<const mesh::EdgeMaps> maps;
  int64_t out_rows = 0;
  int64_t in_rows = 0;
  Tensor forward(const Tensor& x);
  std::vector<Tensor> backward(const Tensor& g, Needs n);
};

}  // namespace ops
}  // namespace geograd

namespace geograd::mesh {

// The op above, with constant maps shared by forward and backward.
inline Tensor mesh_edge_map(const Tensor& x, std::shared_ptr<const EdgeMaps> maps, int64_t out_rows) {
  return record(ops::MeshEdgeMap{std::move(maps), out_rows}, x);
}

struct PoolResult {
  Tensor x;                                             // (B, target, C), rows past a mesh's edges zero
  std::vector<MeshTopology> meshes;                     // the pooled topologies
  std::vector<std::shared_ptr<const PoolHistory>> history;  // one per mesh, for mesh_unpool
  // The pooled meshes' neighbour tables (B, target, 4), as mesh_conv reads them.
  Tensor gemm() const { return gemm_table(meshes, x.size(1)); }
};

// x: (B, E, C) features of the meshes (E >= every mesh's edge count; rows past
// a mesh's edges are padding and ignored). Each mesh is pooled until it has at
// most `target` edges (a step removes 3, so it ends at target, target-1 or
// target-2); a mesh that has no more than target edges already is left as is.
PoolResult mesh_pool(const Tensor& x, const std::vector<MeshTopology>& meshes, int64_t target,
                     const PoolOptions& options = {});

}  // namespace geograd::mesh
