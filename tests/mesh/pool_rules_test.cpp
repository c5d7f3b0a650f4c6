// MeshPool's rules one at a time, on meshes built so that one rule decides:
// the priority (squared L2 norm, ties to the lower id), what one collapse does
// to the table, groups and vertices, the boundary rule, the valence-3 cleanup
// (and the parity quirk that follows it), the link condition and the
// unreachable-target error.
#include <gtest/gtest.h>

#include <algorithm>

#include "geograd/mesh/mesh_pool.h"
#include "mesh/pool_fixtures.h"

using namespace geograd;
using namespace geograd::testing;
using mesh::PoolMode;

namespace {

std::vector<int32_t> group_of(const mesh::PoolHistory& h, int32_t old_id) {
  const auto it = std::find(h.kept.begin(), h.kept.end(), old_id);
  if (it == h.kept.end()) return {};
  const size_t i = it - h.kept.begin();
  return {h.group_index.begin() + h.group_offset[i], h.group_index.begin() + h.group_offset[i + 1]};
}

bool kept(const mesh::PoolHistory& h, int32_t old_id) {
  return std::find(h.kept.begin(), h.kept.end(), old_id) != h.kept.end();
}

std::vector<int32_t> sorted(std::vector<int32_t> v) {
  std::sort(v.begin(), v.end());
  return v;
}

}  // namespace

// Edge 100 has the smallest squared norm; one collapse reaches the target.
TEST(PoolRules, OneCollapseFoldsBothFacesIntoTheirFirstEdges) {
  const std::vector<mesh::MeshTopology> in{topology(icosphere(2))};
  const mesh::MeshTopology& t = in[0];
  const int32_t e = 100, a = t.gemm[4 * e], b = t.gemm[4 * e + 1], c = t.gemm[4 * e + 2], d = t.gemm[4 * e + 3];
  const int32_t va = t.edges[2 * e], vb = t.edges[2 * e + 1];
  const mesh::PoolResult r = mesh::mesh_pool(keyed_features(480, {{e, {0.1, 0.0}}}), in, 477);
  const mesh::PoolHistory& h = *r.history[0];
  EXPECT_EQ(h.collapses, 1);
  EXPECT_EQ(h.triplet_removals, 0);
  EXPECT_FALSE(kept(h, e) || kept(h, b) || kept(h, d));
  EXPECT_EQ(group_of(h, a), sorted({a, b, e}));
  EXPECT_EQ(group_of(h, c), sorted({c, d, e}));
  for (size_t i = 0; i < h.kept.size(); ++i)
    if (h.kept[i] != a && h.kept[i] != c) EXPECT_EQ(h.group_offset[i + 1] - h.group_offset[i], 1);
  // Unclamped union matrix column sums: b and d united once, e twice.
  for (int32_t j = 0; j < 480; ++j) EXPECT_EQ(h.occurrences[j], j == e ? 3.0 : (j == b || j == d) ? 2.0 : 1.0) << j;
  // v_b merged into v_a at the midpoint; every edge that named v_b now names v_a.
  const mesh::MeshTopology& p = r.meshes[0];
  EXPECT_FALSE(p.vertex_alive[vb]);
  for (int k = 0; k < 3; ++k) EXPECT_DOUBLE_EQ(p.vertices[3 * va + k], (t.vertices[3 * va + k] + t.vertices[3 * vb + k]) / 2);
  EXPECT_EQ(std::count(p.edges.begin(), p.edges.end(), vb), 0);
  EXPECT_EQ(std::count(p.edges.begin(), p.edges.end(), va), std::count(t.edges.begin(), t.edges.end(), va) +
                                                                  std::count(t.edges.begin(), t.edges.end(), vb) - 4);
}

// (0.3, 0.4) has squared norm 0.25 < 0.36 = |(0.6, 0)|^2, though its sum and L1 norm are larger.
TEST(PoolRules, PriorityIsTheSquaredNormAndTiesGoToTheLowerId) {
  const std::vector<mesh::MeshTopology> in{topology(icosphere(2))};
  const int32_t first = 300, second = 40;
  auto collapsed = [&](const Tensor& x) {
    const mesh::PoolResult r = mesh::mesh_pool(x, in, 477);
    const mesh::PoolHistory& h = *r.history[0];
    EXPECT_EQ(h.collapses, 1);
    std::vector<int32_t> gone;
    for (int32_t j = 0; j < 480; ++j)
      if (!kept(h, j) && h.occurrences[j] == 3.0) gone.push_back(j);  // the collapsed edge: united twice
    return gone;
  };
  EXPECT_EQ(collapsed(keyed_features(480, {{first, {0.3, 0.4}}, {second, {0.6, 0.0}}})), std::vector<int32_t>{first});
  EXPECT_EQ(collapsed(keyed_features(480, {{first, {0.5, 0.0}}, {second, {0.0, 0.5}}})), std::vector<int32_t>{second});
  EXPECT_EQ(collapsed(Tensor::zeros({1, 480, 2}, DType::F64)), std::vector<int32_t>{0});
}

// Boundary edges, and edges with a boundary anywhere in their 1-ring, never collapse.
TEST(PoolRules, BoundaryEdgesSurviveAndTheOpenMeshStaysADisk) {
  const std::vector<mesh::MeshTopology> in{topology(grid(14, 12))};
  const mesh::MeshTopology& t = in[0];
  std::vector<int32_t> boundary;
  for (int32_t e = 0; e < t.num_edges(); ++e)
    if (std::count(t.gemm.begin() + 4 * e, t.gemm.begin() + 4 * e + 4, -1) > 0) boundary.push_back(e);
  ASSERT_EQ(boundary.size(), 2u * (14 + 12));
  for (PoolMode mode : {PoolMode::parity, PoolMode::exact}) {
    const mesh::PoolResult r = mesh::mesh_pool(random_tensor({1, t.num_edges(), 3}, DType::F64, 3), in, 380, {mode});
    const mesh::PoolHistory& h = *r.history[0];
    for (int32_t e : boundary) EXPECT_TRUE(kept(h, e)) << "boundary edge " << e << " was removed";
    EXPECT_EQ(std::count(r.meshes[0].gemm.begin(), r.meshes[0].gemm.end(), -1),
              std::count(t.gemm.begin(), t.gemm.end(), -1));
    EXPECT_EQ(mesh::check_topology(r.meshes[0]), "");
    EXPECT_EQ(mesh::euler_characteristic(r.meshes[0]), 1);
  }
}

TEST(PoolRules, UnreachableTargetIsAnErrorNamingTheMesh) {
  const std::vector<mesh::MeshTopology> in{topology(icosphere(1)), topology(grid(4, 4))};  // 120 and 56 edges
  std::string message;
  try {
    mesh::mesh_pool(random_tensor({2, 120, 2}, DType::F32, 4), in, 30);
  } catch (const Error& e) {
    message = e.what();
  }
  for (const char* part : {"grid4x4", "batch entry 1", "to 30 edges", "all 56 edges were tried", "boundary"})
    EXPECT_NE(message.find(part), std::string::npos) << "'" << part << "' missing from: " << message;
}

// Edge (p, q) of a face split at its centroid o: o has valence 3 and is removed
// first. The reference then rejects (p, q) (parity: the dead edges still sit in
// the ve lists, so the link test sees o); exact mode collapses it. The second
// cheapest edge, far away, takes the reference's next collapse.
TEST(PoolRules, Valence3RemovalThenParityRejectsTheEdgeAndExactCollapsesIt) {
  const Soup soup = with_valence3(icosphere(2), 0);
  const std::vector<mesh::MeshTopology> in{topology(soup)};
  const mesh::MeshTopology& t = in[0];
  const int32_t p = soup.faces[0], q = soup.faces[1], o = static_cast<int32_t>(t.num_vertices() - 1);
  const int32_t pq = edge_between(t, p, q);
  // The edge farthest from o.
  int32_t far = -1;
  double best = 0;
  for (int32_t e = 0; e < t.num_edges(); ++e) {
    double dist = 0;
    for (int k = 0; k < 3; ++k) {
      const double m = (t.vertices[3 * t.edges[2 * e] + k] + t.vertices[3 * t.edges[2 * e + 1] + k]) / 2;
      dist += (m - t.vertices[3 * o + k]) * (m - t.vertices[3 * o + k]);
    }
    if (dist > best) best = dist, far = e;
  }
  const Tensor x = keyed_features(t.num_edges(), {{pq, {0.1, 0}}, {far, {0.5, 0}}});
  const int64_t E = t.num_edges();
  for (PoolMode mode : {PoolMode::parity, PoolMode::exact}) {
    const mesh::PoolResult r = mesh::mesh_pool(x, in, E - 6, {mode});
    const mesh::PoolHistory& h = *r.history[0];
    EXPECT_EQ(h.triplet_removals, 1);
    EXPECT_EQ(h.collapses, 1);
    EXPECT_FALSE(r.meshes[0].vertex_alive[o]);
    EXPECT_EQ(kept(h, pq), mode == PoolMode::parity);
    EXPECT_EQ(kept(h, far), mode == PoolMode::exact);
    // What the ve lists hold afterwards: exactly the incident edges in exact
    // mode; in parity mode the three dead edges became stale entries "edge 0".
    const mesh::MeshTopology& m = r.meshes[0];
    int64_t lists_with_stale = 0;
    for (int32_t v = 0; v < m.num_vertices(); ++v) {
      if (!m.vertex_alive[v]) continue;
      std::vector<int32_t> incident;
      for (int32_t e = 0; e < m.num_edges(); ++e)
        if (m.edges[2 * e] == v || m.edges[2 * e + 1] == v) incident.push_back(e);
      lists_with_stale += sorted(m.ve[v]) != incident;
    }
    EXPECT_EQ(lists_with_stale > 0, mode == PoolMode::parity);
  }
}

// On a 3-segment torus the three edges around the tube form a triangle that is
// not a face, so their endpoints share 3 neighbours: the link condition refuses
// them and the next edge in priority order is collapsed instead.
TEST(PoolRules, LinkConditionRefusesAnEdgeOfANonFaceTriangle) {
  const std::vector<mesh::MeshTopology> in{topology(torus(8, 3))};
  const mesh::MeshTopology& t = in[0];
  const int32_t around = edge_between(t, 2 * 3 + 0, 2 * 3 + 1);  // ring 2, around the tube
  const int32_t along = edge_between(t, 6 * 3 + 0, 7 * 3 + 0);   // rings 6 -> 7, along the torus
  ASSERT_GE(around, 0);
  ASSERT_GE(along, 0);
  for (PoolMode mode : {PoolMode::parity, PoolMode::exact}) {
    const mesh::PoolResult r =
        mesh::mesh_pool(keyed_features(t.num_edges(), {{around, {0.1, 0}}, {along, {0.5, 0}}}), in, 69, {mode});
    const mesh::PoolHistory& h = *r.history[0];
    EXPECT_TRUE(kept(h, around));
    EXPECT_FALSE(kept(h, along));
    EXPECT_EQ(h.collapses, 1);
    EXPECT_EQ(mesh::check_topology(r.meshes[0]), "");
  }
}

// An interior edge whose two endpoints are on (different) boundaries, with
// the boundary out of reach of the 1-ring test: at each endpoint one face
// far from e is deleted. The reference collapses e and pinches the mesh;
// exact mode refuses and collapses the next edge instead.
TEST(PoolRules, ExactModeRefusesToJoinTwoBoundaryVertices) {
  Soup soup = icosphere(2);
  const int64_t F = static_cast<int64_t>(soup.faces.size() / 3);
  auto has = [&](int64_t f, int32_t v) {
    return soup.faces[3 * f] == v || soup.faces[3 * f + 1] == v || soup.faces[3 * f + 2] == v;
  };
  auto shared = [&](int64_t f, int64_t g) {
    int n = 0;
    for (int k = 0; k < 3; ++k) n += has(g, soup.faces[3 * f + k]);
    return n;
  };
  // A face at v sharing no edge with e's two faces (nor touching w), or -1.
  auto far_face = [&](int32_t v, int32_t w) {
    std::vector<int64_t> around, of_e;
    for (int64_t f = 0; f < F; ++f)
      if (has(f, v)) (has(f, w) ? of_e : around).push_back(f);
    if (around.size() != 4 || of_e.size() != 2) return int64_t{-1};  // valence 6 only
    for (int64_t f : around)
      if (shared(f, of_e[0]) < 2 && shared(f, of_e[1]) < 2) return f;
    return int64_t{-1};
  };
  const mesh::MeshTopology whole = topology(soup);
  int32_t va = -1, vb = -1;
  int64_t fa = -1, fb = -1;
  for (int32_t e = 0; e < whole.num_edges() && fa < 0; ++e) {
    va = whole.edges[2 * e], vb = whole.edges[2 * e + 1];
    fa = far_face(va, vb), fb = far_face(vb, va);
    if (fa < 0 || fb < 0 || shared(fa, fb) > 0) fa = -1;
  }
  ASSERT_GE(fa, 0);
  for (int64_t f : {std::max(fa, fb), std::min(fa, fb)}) soup.faces.erase(soup.faces.begin() + 3 * f, soup.faces.begin() + 3 * f + 3);
  const std::vector<mesh::MeshTopology> in{topology(soup)};
  const int32_t e = edge_between(in[0], va, vb), next = (e + 200) % 480;
  const Tensor x = keyed_features(in[0].num_edges(), {{e, {0.1, 0}}, {next, {0.5, 0}}});
  for (PoolMode mode : {PoolMode::parity, PoolMode::exact}) {
    const mesh::PoolResult r = mesh::mesh_pool(x, in, in[0].num_edges() - 3, {mode});
    EXPECT_EQ(kept(*r.history[0], e), mode == PoolMode::exact);
    EXPECT_EQ(mesh::check_topology(r.meshes[0]), "");
    EXPECT_EQ(mesh::pinched_vertices(r.meshes[0]), mode == PoolMode::parity ? 1 : 0);
  }
}
