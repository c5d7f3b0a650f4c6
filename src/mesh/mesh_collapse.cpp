// One pooling level of one mesh, following the reference's rules
// (models/layers/mesh_pool.py, mesh_union.py, mesh.py) on flat arrays. Slot
// pairs: (0, 1) is one face of an edge, (2, 3) the other; for an edge e and
// slot s, side(e, s) is e's slot in the neighbour's row, and that neighbour's
// other face is its outer pair.
//
// Vertex renaming: when v_b merges into v_a, the reference rewrites every
// occurrence of v_b in the whole edge array, dead edges included (their stale
// ve entries still name them). A union-find over vertex ids gives the same
// names without the O(E) sweep per collapse.
#include "mesh_collapse.h"

#include <algorithm>
#include <numeric>

#include "geograd/core/error.h"
#include "union_rows.h"

namespace geograd::mesh::detail {
namespace {

// The slot pair of a neighbour's row that is not the face it shares with e.
int outer_pair(int side) { return (side & 2) ^ 2; }

class Collapser {
 public:
  Collapser(const MeshTopology& in, int64_t target, PoolMode mode, int64_t batch_entry)
      : in_(in),
        target_(target),
        mode_(mode),
        batch_entry_(batch_entry),
        count_(in.num_edges()),
        gemm_(in.gemm),
        sides_(in.sides),
        ve_(in.ve),
        pos_(in.vertices),
        vertex_alive_(in.vertex_alive),
        edge_alive_(static_cast<size_t>(in.num_edges()), 1),
        parent_(static_cast<size_t>(in.num_vertices())),
        groups_(in.num_edges()) {
    std::iota(parent_.begin(), parent_.end(), 0);
  }

  void run(const std::vector<int32_t>& order) {
    for (int32_t e : order) {
      if (count_ <= target_) break;
      if (edge_alive_[e]) try_collapse(e);
    }
    GEOGRAD_CHECK(count_ <= target_, "mesh_pool: cannot pool ", where(), " to ", target_, " edges: all ",
                  in_.num_edges(), " edges were tried and ", count_, " remain (", collapses_, " collapses, ",
                  triplets_, " valence-3 vertex removals). Edges whose 1-ring touches a boundary never collapse, and "
                  "small or non-manifold meshes run out of valid collapses: use a higher target or a cleaner mesh");
  }

  PooledMesh finish();

 private:
  struct Valence3 {  // an apex of valence 3 beside e: its edges a, b, m and the two edges beyond
    int32_t a, b, m, ua, ub;
    int usa, usb;  // slots of a in ua's row, of b in ub's row
  };

  int32_t& nb(int32_t e, int k) { return gemm_[4 * e + k]; }
  int32_t& side(int32_t e, int k) { return sides_[4 * e + k]; }
  int32_t find(int32_t v) {
    while (parent_[v] != v) v = parent_[v] = parent_[parent_[v]];
    return v;
  }
  int32_t vertex(int32_t e, int k) { return find(in_.edges[2 * e + k]); }
  std::string where() const {
    return ::geograd::detail::concat("mesh '", in_.source, "' (batch entry ", batch_entry_, ")");
  }

  void link(int32_t e, int k, int32_t n, int kn) {
    nb(e, k) = n, side(e, k) = kn;
    nb(n, kn) = e, side(n, kn) = k;
  }

  void drop_from_ve(int32_t e) {
    for (int k = 0; k < 2; ++k) {
      std::vector<int32_t>& list = ve_[vertex(e, k)];
      auto it = std::find(list.begin(), list.end(), e);
      if (it == list.end()) continue;
      *it = list.back();  // order is irrelevant: lists are only read as sets
      list.pop_back();
    }
  }

  bool boundary_near(int32_t e) {
    for (int k = 0; k < 4; ++k) {
      const int32_t n = nb(e, k);
      if (n < 0) return true;
      for (int j = 0; j < 4; ++j)
        if (nb(n, j) < 0) return true;
    }
    return false;
  }

  void try_collapse(int32_t e) {
    if (boundary_near(e) || !clear_valence3(e, 0) || !clear_valence3(e, 2) || !link_condition(e)) return;
    collapse(e);
  }

  // Removes valence-3 apexes on side s of e while there are any; false when the
  // target is reached or a boundary comes into e's 1-ring, which rejects e.
  bool clear_valence3(int32_t e, int s) {
    if (count_ <= target_) return false;
    Valence3 t;
    while (find_valence3(e, s, t)) {
      remove_valence3(e, s, t);
      if (count_ <= target_ || boundary_near(e)) return false;
    }
    return true;
  }

  // The apex of face (e, a, b) has valence 3 when the faces beyond a and b share an edge m.
  bool find_valence3(int32_t e, int s, Valence3& t) {
    const int32_t a = nb(e, s), b = nb(e, s + 1);
    const int oa = outer_pair(side(e, s)), ob = outer_pair(side(e, s + 1));
    const int32_t beyond_a[2] = {nb(a, oa), nb(a, oa + 1)}, beyond_b[2] = {nb(b, ob), nb(b, ob + 1)};
    int matches = 0, i = 0, j = 0;
    for (int ii = 0; ii < 2; ++ii)
      for (int jj = 0; jj < 2; ++jj)
        if (beyond_a[ii] == beyond_b[jj]) ++matches, i = ii, j = jj;
    if (matches == 0) return false;
    GEOGRAD_CHECK(matches == 1, "mesh_pool: ", where(), ": the faces beyond edges ", a, " and ", b, " (beside edge ", e,
                  ") are the same face; the mesh is degenerate there (the reference fails an assertion here)");
    t = {a, b, beyond_a[i], beyond_a[1 - i], beyond_b[1 - j], side(a, oa + 1 - i), side(b, ob + 1 - j)};
    return true;
  }

  // Deletes the apex and its 3 edges: face (e, ua, ub) takes the place of the three faces.
  void remove_valence3(int32_t e, int s, const Valence3& t) {
    link(e, s, t.ua, t.usa);
    link(e, s + 1, t.ub, t.usb);
    link(t.ua, t.usa ^ 1, t.ub, t.usb ^ 1);
    groups_.unite(t.a, e);
    groups_.unite(t.b, e);
    groups_.unite(t.a, t.ua);
    groups_.unite(t.m, t.ua);
    groups_.unite(t.b, t.ub);
    groups_.unite(t.m, t.ub);
    int32_t apex = -1;
    int shared = 0;
    for (int k = 0; k < 2; ++k) {
      const int32_t v = vertex(t.a, k);
      if ((v == vertex(t.b, 0) || v == vertex(t.b, 1)) && (v == vertex(t.m, 0) || v == vertex(t.m, 1))) apex = v, ++shared;
    }
    GEOGRAD_CHECK(shared == 1, "mesh_pool: ", where(), ": edges ", t.a, ", ", t.b, ", ", t.m, " beside edge ", e,
                  " do not meet at one vertex; the mesh is degenerate there (the reference fails an assertion here)");
    for (int32_t x : {t.a, t.b, t.m}) {
      edge_alive_[x] = 0;
      if (mode_ == PoolMode::exact) drop_from_ve(x);  // parity: the reference leaves them listed
    }
    // A pinched apex (another fan of faces meets there) lives on in that fan.
    // The reference marks it dead regardless, but only its exports read that.
    if (!used_by_live_edge(apex)) vertex_alive_[apex] = 0;
    count_ -= 3;
    ++triplets_;
  }

  // In exact mode ve[v] is exactly v's edges.
  bool on_boundary(int32_t v) {
    for (int32_t id : ve_[v])
      for (int k = 0; k < 4; ++k)
        if (nb(id, k) < 0) return true;
    return false;
  }

  // Live edges at v are always listed in ve[v] (stale entries may be too).
  bool used_by_live_edge(int32_t v) {
    for (int32_t id : ve_[v])
      if (edge_alive_[id] && (vertex(id, 0) == v || vertex(id, 1) == v)) return true;
    return false;
  }

  // |V(ve[v_a]) ∩ V(ve[v_b]) \ {v_a, v_b}| == 2, V(list) = every endpoint of the listed edges.
  bool link_condition(int32_t e) {
    const int32_t va = vertex(e, 0), vb = vertex(e, 1);
    // Two boundary vertices joined by an interior edge would merge into a
    // pinched vertex. The reference does not check (its 1-ring boundary test
    // does not reach far enough round high-valence vertices); exact mode does.
    if (mode_ == PoolMode::exact && on_boundary(va) && on_boundary(vb)) return false;
    ring(va, ring_a_);
    ring(vb, ring_b_);
    int shared = 0;
    for (size_t i = 0, j = 0; i < ring_a_.size() && j < ring_b_.size();) {
      if (ring_a_[i] < ring_b_[j]) {
        ++i;
      } else if (ring_b_[j] < ring_a_[i]) {
        ++j;
      } else {
        shared += ring_a_[i] != va && ring_a_[i] != vb;
        ++i, ++j;
      }
    }
    return shared == 2;
  }

  void ring(int32_t v, std::vector<int32_t>& out) {
    out.clear();
    for (int32_t id : ve_[v]) out.insert(out.end(), {vertex(id, 0), vertex(id, 1)});
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  }

  // b (resp. d) is deleted, a (resp. c) takes over b's outer face.
  void fold_side(int32_t e, int s) {
    const int32_t a = nb(e, s), b = nb(e, s + 1);
    const int base = side(e, s) & ~1, ob = outer_pair(side(e, s + 1));
    const int32_t b0 = nb(b, ob), b1 = nb(b, ob + 1);
    link(a, base, b0, side(b, ob));
    link(a, base + 1, b1, side(b, ob + 1));
    groups_.unite(b, a);
    groups_.unite(e, a);
    drop_from_ve(b);
    edge_alive_[b] = 0;
    --count_;
  }

  void collapse(int32_t e) {
    fold_side(e, 0);
    fold_side(e, 2);
    drop_from_ve(e);
    const int32_t va = vertex(e, 0), vb = vertex(e, 1);
    for (int k = 0; k < 3; ++k) pos_[3 * va + k] = (pos_[3 * va + k] + pos_[3 * vb + k]) / 2;
    vertex_alive_[vb] = 0;
    ve_[va].insert(ve_[va].end(), ve_[vb].begin(), ve_[vb].end());
    ve_[vb].clear();
    parent_[vb] = va;
    edge_alive_[e] = 0;
    --count_;
    ++collapses_;
  }

  const MeshTopology& in_;
  const int64_t target_;
  const PoolMode mode_;
  const int64_t batch_entry_;
  int64_t count_;
  std::vector<int32_t> gemm_, sides_;
  std::vector<std::vector<int32_t>> ve_;
  std::vector<double> pos_;
  std::vector<uint8_t> vertex_alive_, edge_alive_;
  std::vector<int32_t> parent_;
  UnionRows groups_;
  std::vector<int32_t> ring_a_, ring_b_;
  int64_t collapses_ = 0, triplets_ = 0;
};

// The reference's mesh.clean: compact the live edges (keeping their order),
// re-index gemm and ve, and record the level's history.
PooledMesh Collapser::finish() {
  const int64_t E0 = in_.num_edges();
  std::vector<int32_t> new_id(static_cast<size_t>(E0), -1);
  int32_t n = 0;
  for (int64_t e = 0; e < E0; ++e)
    if (edge_alive_[e]) new_id[e] = n++;
  PooledMesh out;
  MeshTopology& t = out.mesh;
  t.source = in_.source;
  t.edges.reserve(2 * static_cast<size_t>(n));
  t.gemm.reserve(4 * static_cast<size_t>(n));
  t.sides.reserve(4 * static_cast<size_t>(n));
  PoolHistory& h = out.history;
  h.group_offset.reserve(static_cast<size_t>(n) + 1);
  h.group_offset.push_back(0);
  for (int32_t e = 0; e < E0; ++e) {
    if (!edge_alive_[e]) continue;
    t.edges.insert(t.edges.end(), {vertex(e, 0), vertex(e, 1)});
    h.kept.push_back(e);
    for (int k = 0; k < 4; ++k) {
      const int32_t m = nb(e, k);
      GEOGRAD_CHECK(m < 0 || edge_alive_[m], "mesh_pool: ", where(), ": internal error, live edge ", e,
                    " kept a removed neighbour ", m);
      t.gemm.push_back(m < 0 ? -1 : new_id[m]);
      t.sides.push_back(side(e, k));
    }
    groups_.for_each_in_group(e, [&](int32_t j) { h.group_index.push_back(j); });
    h.group_offset.push_back(static_cast<int32_t>(h.group_index.size()));
  }
  // ve: live ids re-indexed; stale ones become edge 0 as in the reference
  // (parity) -- exact mode has none left.
  t.ve = std::move(ve_);
  for (size_t v = 0; v < t.ve.size(); ++v) {
    std::vector<int32_t>& list = t.ve[v];
    if (!vertex_alive_[v]) {
      std::vector<int32_t>().swap(list);
      continue;
    }
    size_t kept = 0;
    for (int32_t id : list) {
      if (edge_alive_[id]) list[kept++] = new_id[id];
      else if (mode_ == PoolMode::parity && n > 0) list[kept++] = 0;
    }
    list.resize(kept);
  }
  t.vertices = std::move(pos_);
  t.vertex_alive = std::move(vertex_alive_);
  h.source = in_.source;
  h.edges_before = E0;
  h.edges_after = n;
  h.gemm_before = in_.gemm;
  h.occurrences = groups_.occurrences();
  h.collapses = collapses_;
  h.triplet_removals = triplets_;
  return out;
}

}  // namespace

PooledMesh pool_one_mesh(const MeshTopology& in, const std::vector<int32_t>& order, int64_t target, PoolMode mode,
                         int64_t batch_entry) {
  Collapser c(in, target, mode, batch_entry);
  c.run(order);
  return c.finish();
}

}  // namespace geograd::mesh::detail
