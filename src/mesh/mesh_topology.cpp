#include "geograd/mesh/mesh_topology.h"

#include <algorithm>
#include <numeric>
#include <sstream>

#include "geograd/core/error.h"

namespace geograd::mesh {
namespace {

// The vertex edges u and v share, or -1.
int32_t common_vertex(const std::vector<int32_t>& edges, int32_t u, int32_t v) {
  const int32_t a0 = edges[2 * u], a1 = edges[2 * u + 1], b0 = edges[2 * v], b1 = edges[2 * v + 1];
  if (a0 == b0 || a0 == b1) return a0;
  if (a1 == b0 || a1 == b1) return a1;
  return -1;
}

bool joins(const std::vector<int32_t>& edges, int32_t e, int32_t p, int32_t q) {
  const int32_t a = edges[2 * e], b = edges[2 * e + 1];
  return (a == p && b == q) || (a == q && b == p);
}

template <class... Args>
std::string say(const MeshTopology& t, const Args&... args) {
  return detail::concat("mesh '", t.source, "': ", args...);
}

// The rules for one slot pair (s, s+1) of edge e; empty if they hold.
std::string check_face(const MeshTopology& t, int32_t e, int s) {
  const int64_t E = t.num_edges();
  const int32_t* g = t.gemm.data();
  const int32_t* sd = t.sides.data();
  const int32_t p0 = g[4 * e + s], p1 = g[4 * e + s + 1];
  if ((p0 < 0) != (p1 < 0)) return say(t, "edge ", e, " has one of the neighbours in slots ", s, ", ", s + 1, " missing");
  if (p0 < 0) return {};
  for (int k = s; k < s + 2; ++k) {
    const int32_t n = g[4 * e + k], side = sd[4 * e + k];
    if (n >= E || n == e) return say(t, "edge ", e, " slot ", k, " holds ", n, ", not another edge of ", E);
    if (side < 0 || side > 3 || g[4 * n + side] != e || sd[4 * n + side] != k)
      return say(t, "edge ", e, " slot ", k, " -> edge ", n, " is not mirrored by gemm/sides");
  }
  const int32_t y = common_vertex(t.edges, e, p0), x = common_vertex(t.edges, e, p1),
                z = common_vertex(t.edges, p0, p1);
  if (x < 0 || y < 0 || z < 0 || x == y || y == z || x == z || !joins(t.edges, p0, y, z) ||
      !joins(t.edges, p1, z, x))
    return say(t, "edges ", e, ", ", p0, ", ", p1, " (slots ", s, ", ", s + 1, " of ", e, ") are not a triangle");
  // p0's row must hold the same face: e and p1 in one slot pair, and so p1's.
  if (g[4 * p0 + (sd[4 * e + s] ^ 1)] != p1 || g[4 * p1 + (sd[4 * e + s + 1] ^ 1)] != p0)
    return say(t, "face (", e, ", ", p0, ", ", p1, ") is not listed by all three of its edges");
  return {};
}

}  // namespace

int64_t pinched_vertices(const MeshTopology& t) {
  const int64_t V = t.num_vertices(), E = t.num_edges();
  std::vector<int32_t> offset(static_cast<size_t>(V) + 1, 0), at(static_cast<size_t>(2 * E));
  for (int64_t i = 0; i < 2 * E; ++i) ++offset[t.edges[i] + 1];
  for (int64_t v = 0; v < V; ++v) offset[v + 1] += offset[v];
  std::vector<int32_t> fill(offset.begin(), offset.end() - 1);
  for (int64_t i = 0; i < 2 * E; ++i) at[fill[t.edges[i]]++] = static_cast<int32_t>(i / 2);
  std::vector<int32_t> parent;
  int64_t pinched = 0;
  for (int64_t v = 0; v < V; ++v) {
    const int32_t* ring = at.data() + offset[v];
    const int32_t n = offset[v + 1] - offset[v];
    parent.resize(n);
    std::iota(parent.begin(), parent.end(), 0);
    auto find = [&](int32_t i) {
      while (parent[i] != i) i = parent[i] = parent[parent[i]];
      return i;
    };
    auto local = [&](int32_t edge) { return static_cast<int32_t>(std::find(ring, ring + n, edge) - ring); };
    for (int32_t i = 0; i < n; ++i)
      for (int s = 0; s < 4; s += 2) {
        const int32_t p0 = t.gemm[4 * ring[i] + s], p1 = t.gemm[4 * ring[i] + s + 1];
        if (p0 < 0) continue;
        const int32_t other = (t.edges[2 * p0] == v || t.edges[2 * p0 + 1] == v) ? p0 : p1;
        const int32_t j = local(other);
        if (j < n) parent[find(i)] = find(j);
      }
    int32_t fans = 0;
    for (int32_t i = 0; i < n; ++i) fans += find(i) == i;
    pinched += fans > 1;
  }
  return pinched;
}

MeshTopology make_topology(const EdgeMesh& mesh) {
  const int64_t E = mesh.num_edges(), V = mesh.num_vertices();
  GEOGRAD_CHECK(mesh.edges.size() == static_cast<size_t>(2 * E) && mesh.gemm.size() == static_cast<size_t>(4 * E) &&
                    mesh.sides.size() == static_cast<size_t>(4 * E) && mesh.vertices.size() == static_cast<size_t>(3 * V),
                "make_topology: mesh '", mesh.source, "' has ", mesh.edges.size(), " edge, ", mesh.gemm.size(),
                " gemm and ", mesh.sides.size(), " sides entries for ", E, " edges (expected 2E, 4E, 4E)");
  MeshTopology t;
  t.source = mesh.source;
  t.edges = mesh.edges;
  t.gemm = mesh.gemm;
  t.sides = mesh.sides;
  t.vertices = mesh.vertices;
  t.vertex_alive.assign(static_cast<size_t>(V), 1);
  t.ve.resize(static_cast<size_t>(V));
  for (int64_t e = 0; e < E; ++e)
    for (int k = 0; k < 2; ++k) {
      const int32_t v = mesh.edges[2 * e + k];
      GEOGRAD_CHECK(v >= 0 && v < V, "make_topology: mesh '", mesh.source, "': edge ", e, " names vertex ", v, " of ",
                    V);
      t.ve[v].push_back(static_cast<int32_t>(e));
    }
  return t;
}

Tensor gemm_table(const std::vector<MeshTopology>& batch, int64_t rows) {
  const int64_t B = static_cast<int64_t>(batch.size());
  Tensor out = Tensor::full(Shape{B, rows, 4}, -1, DType::I32);
  int32_t* p = out.data<int32_t>();
  for (int64_t b = 0; b < B; ++b) {
    const MeshTopology& t = batch[b];
    GEOGRAD_CHECK_SHAPE(t.num_edges() <= rows, "gemm_table: mesh '", t.source, "' has ", t.num_edges(),
                        " edges, more than the ", rows, " rows asked for");
    std::copy(t.gemm.begin(), t.gemm.end(), p + b * rows * 4);
  }
  return out;
}

std::vector<int32_t> topology_faces(const MeshTopology& t) {
  std::vector<int32_t> faces;
  for (int32_t e = 0; e < t.num_edges(); ++e)
    for (int s = 0; s < 4; s += 2) {
      const int32_t p0 = t.gemm[4 * e + s], p1 = t.gemm[4 * e + s + 1];
      if (p0 < 0 || e > p0 || e > p1) continue;  // each face once, from its lowest edge
      // e runs x -> y, p0 y -> z, p1 z -> x.
      faces.insert(faces.end(), {common_vertex(t.edges, e, p1), common_vertex(t.edges, e, p0),
                                 common_vertex(t.edges, p0, p1)});
    }
  return faces;
}

std::string check_topology(const MeshTopology& t) {
  const int64_t E = t.num_edges(), V = t.num_vertices();
  if (t.edges.size() != static_cast<size_t>(2 * E) || t.gemm.size() != static_cast<size_t>(4 * E) ||
      t.sides.size() != static_cast<size_t>(4 * E) || t.ve.size() != static_cast<size_t>(V) ||
      t.vertices.size() != static_cast<size_t>(3 * V))
    return say(t, "array sizes disagree");
  for (int32_t e = 0; e < E; ++e) {
    const int32_t u = t.edges[2 * e], v = t.edges[2 * e + 1];
    if (u < 0 || v < 0 || u >= V || v >= V || u == v || !t.vertex_alive[u] || !t.vertex_alive[v])
      return say(t, "edge ", e, " joins ", u, " and ", v, ", not two distinct live vertices");
    for (int s = 0; s < 4; s += 2)
      if (std::string m = check_face(t, e, s); !m.empty()) return m;
    const int32_t* g = t.gemm.data() + 4 * e;
    if (g[0] >= 0 && g[2] >= 0 && std::min(g[0], g[1]) == std::min(g[2], g[3]) &&
        std::max(g[0], g[1]) == std::max(g[2], g[3]))
      return say(t, "edge ", e, " has the same face on both sides");
    // Slot 0 (2) is the next edge of the first (second) face: they leave e at opposite ends.
    if (g[0] >= 0 && g[2] >= 0 && common_vertex(t.edges, e, g[0]) == common_vertex(t.edges, e, g[2]))
      return say(t, "the two faces of edge ", e, " are oriented inconsistently");
    for (int32_t w : {u, v})
      if (std::find(t.ve[w].begin(), t.ve[w].end(), e) == t.ve[w].end())
        return say(t, "edge ", e, " is missing from the edge list of its vertex ", w);
  }
  std::vector<std::pair<int32_t, int32_t>> pairs(static_cast<size_t>(E));
  for (int32_t e = 0; e < E; ++e) pairs[e] = std::minmax(t.edges[2 * e], t.edges[2 * e + 1]);
  std::vector<int32_t> order(static_cast<size_t>(E));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int32_t a, int32_t b) { return pairs[a] < pairs[b]; });
  for (size_t i = 1; i < order.size(); ++i)
    if (pairs[order[i]] == pairs[order[i - 1]])
      return say(t, "edges ", order[i - 1], " and ", order[i], " both join vertices ", pairs[order[i]].first, " and ",
                 pairs[order[i]].second);
  return {};
}

int64_t euler_characteristic(const MeshTopology& t) {
  std::vector<uint8_t> used(static_cast<size_t>(t.num_vertices()), 0);
  for (int32_t v : t.edges) used[v] = 1;
  const int64_t V = std::count(used.begin(), used.end(), 1);
  return V - t.num_edges() + static_cast<int64_t>(topology_faces(t).size() / 3);
}

}  // namespace geograd::mesh
