// MeshPool invariants over several levels, in both modes: the pooled edge table
// stays a consistent manifold (no pinched vertex) with the same Euler characteristic, edge counts hit
// the targets, groups and occurrences are well formed, pooled features are group
// means, the input is untouched, results do not depend on the thread count, and
// a 100k-edge mesh pools in well under seconds.
#include <gtest/gtest.h>

#include <chrono>
#include <set>

#include "geograd/core/parallel.h"
#include "geograd/mesh/mesh_pool.h"
#include "mesh/pool_fixtures.h"

using namespace geograd;
using namespace geograd::testing;
using mesh::PoolMode;

namespace {

const char* mode_name(PoolMode m) { return m == PoolMode::parity ? "parity" : "exact"; }

int64_t alive_vertices(const mesh::MeshTopology& t) {
  return std::count(t.vertex_alive.begin(), t.vertex_alive.end(), 1);
}

// Everything one level must satisfy, for mesh b of a pool from `before`.
void expect_level_ok(const mesh::MeshTopology& before, const mesh::PoolResult& r, int64_t b, int64_t target) {
  const mesh::MeshTopology& t = r.meshes[b];
  const mesh::PoolHistory& h = *r.history[b];
  SCOPED_TRACE(before.source + " -> " + std::to_string(target));
  EXPECT_EQ(mesh::check_topology(t), "");
  EXPECT_EQ(mesh::pinched_vertices(t), 0);
  EXPECT_EQ(mesh::euler_characteristic(t), mesh::euler_characteristic(before));
  const int64_t E0 = before.num_edges();
  const int64_t want = E0 <= target ? E0 : target;
  EXPECT_LE(t.num_edges(), want);
  EXPECT_GE(t.num_edges(), want - 2);
  EXPECT_EQ(E0 - t.num_edges(), 3 * (h.collapses + h.triplet_removals));
  EXPECT_EQ(alive_vertices(before) - alive_vertices(t), h.collapses + h.triplet_removals);
  ASSERT_EQ(h.edges_before, E0);
  ASSERT_EQ(h.edges_after, t.num_edges());
  EXPECT_EQ(h.gemm_before, before.gemm);
  ASSERT_EQ(static_cast<int64_t>(h.kept.size()), t.num_edges());
  ASSERT_EQ(static_cast<int64_t>(h.group_offset.size()), t.num_edges() + 1);
  ASSERT_EQ(static_cast<int64_t>(h.occurrences.size()), E0);
  // Each group: ascending, holds its own survivor, whose occurrence is 1 (a
  // survivor is never merged into anything); all groups together cover every edge.
  std::vector<int> covered(static_cast<size_t>(E0), 0);
  for (int64_t i = 0; i < t.num_edges(); ++i) {
    const int32_t* g = h.group_index.data() + h.group_offset[i];
    const int32_t n = h.group_offset[i + 1] - h.group_offset[i];
    EXPECT_TRUE(std::is_sorted(g, g + n) && std::adjacent_find(g, g + n) == g + n) << "group " << i;
    EXPECT_TRUE(std::binary_search(g, g + n, h.kept[i])) << "group " << i << " lacks its own edge";
    EXPECT_EQ(h.occurrences[h.kept[i]], 1.0);
    for (int32_t k = 0; k < n; ++k) covered[g[k]] = 1;
  }
  EXPECT_EQ(std::count(covered.begin(), covered.end(), 0), 0) << "an edge is in no group";
  for (double o : h.occurrences) EXPECT_GE(o, 1.0);
}

}  // namespace

TEST(MeshPool, KeepsAManifoldOverSeveralLevels) {
  struct Case {
    Soup soup;
    std::vector<int64_t> targets;
  };
  const std::vector<Case> cases = {
      {icosphere(3), {1500, 1200, 900, 600, 300}},                  // 1920 edges, Euler 2
      {torus(24, 16), {900, 700, 500}},                              // 1152 edges, Euler 0
      {with_valence3(icosphere(2), 3), {400, 300, 200}},            // 483 edges, one valence-3 vertex
      {grid(20, 14), {800, 700}},                                    // 874 edges, open: Euler 1
  };
  for (PoolMode mode : {PoolMode::parity, PoolMode::exact}) {
    SCOPED_TRACE(mode_name(mode));
    for (const Case& c : cases) {
      std::vector<mesh::MeshTopology> level{topology(c.soup)};
      ASSERT_EQ(mesh::check_topology(level[0]), "");
      ASSERT_EQ(mesh::pinched_vertices(level[0]), 0);
      uint64_t seed = 100;
      for (int64_t target : c.targets) {
        const Tensor x = random_tensor({1, level[0].num_edges(), 4}, DType::F32, seed++);
        const mesh::PoolResult r = mesh::mesh_pool(x, level, target, {mode});
        expect_level_ok(level[0], r, 0, target);
        level = r.meshes;
      }
    }
  }
}

TEST(MeshPool, PooledFeaturesAreGroupMeans) {
  const auto meshes = topologies({icosphere(2), torus(12, 10), with_valence3(icosphere(2), 11)});
  const int64_t E = 483, C = 3, target = 300;
  const Tensor x = random_tensor({3, E, C}, DType::F64, 7);
  const mesh::PoolResult r = mesh::mesh_pool(x, meshes, target);
  ASSERT_EQ(r.x.shape(), Shape({3, target, C}));
  for (int64_t b = 0; b < 3; ++b) {
    const mesh::PoolHistory& h = *r.history[b];
    for (int64_t i = 0; i < target; ++i)
      for (int64_t c = 0; c < C; ++c) {
        double want = 0;
        if (i < h.edges_after) {
          const int32_t n = h.group_offset[i + 1] - h.group_offset[i];
          for (int32_t k = h.group_offset[i]; k < h.group_offset[i + 1]; ++k)
            want += x.data<double>()[(b * E + h.group_index[k]) * C + c];
          want /= n;
        }
        EXPECT_NEAR(r.x.data<double>()[(b * target + i) * C + c], want, 1e-14) << b << " " << i;
      }
  }
}

TEST(MeshPool, LeavesItsInputUntouchedAndSmallMeshesAsTheyAre) {
  const auto meshes = topologies({icosphere(2), icosphere(1)});  // 480 and 120 edges
  const auto copy = meshes;
  const Tensor x = random_tensor({2, 480, 2}, DType::F32, 8);
  const mesh::PoolResult r = mesh::mesh_pool(x, meshes, 200);
  for (size_t b = 0; b < meshes.size(); ++b) {
    EXPECT_EQ(meshes[b].gemm, copy[b].gemm);
    EXPECT_EQ(meshes[b].edges, copy[b].edges);
    EXPECT_EQ(meshes[b].ve, copy[b].ve);
  }
  // The 120-edge mesh is already below 200: same table, identity groups, its
  // features copied and zero rows after them.
  const mesh::PoolHistory& h = *r.history[1];
  EXPECT_EQ(h.edges_after, 120);
  EXPECT_EQ(r.meshes[1].gemm, meshes[1].gemm);
  EXPECT_EQ(h.collapses + h.triplet_removals, 0);
  for (int64_t i = 0; i < 200; ++i)
    for (int64_t c = 0; c < 2; ++c)
      EXPECT_EQ(r.x.data<float>()[(200 + i) * 2 + c], i < 120 ? x.data<float>()[(480 + i) * 2 + c] : 0.0f);
}

TEST(MeshPool, SameResultAtEveryThreadCount) {
  const auto meshes = topologies({icosphere(3), torus(24, 16), with_valence3(icosphere(3), 5), grid(20, 14),
                                  icosphere(3), torus(30, 12)});
  const Tensor x = random_tensor({6, 1923, 8}, DType::F32, 9);
  const int before = num_threads();
  std::vector<mesh::PoolResult> runs;
  for (int threads : {1, 2, 2}) {
    set_num_threads(threads);
    runs.push_back(mesh::mesh_pool(x, meshes, 700));
  }
  set_num_threads(before);
  for (size_t k = 1; k < runs.size(); ++k) {
    ASSERT_EQ(std::memcmp(runs[0].x.raw_data(), runs[k].x.raw_data(), runs[0].x.nbytes()), 0);
    for (size_t b = 0; b < meshes.size(); ++b) {
      const auto &p = runs[0], &q = runs[k];
      EXPECT_EQ(p.meshes[b].edges, q.meshes[b].edges);
      EXPECT_EQ(p.meshes[b].gemm, q.meshes[b].gemm);
      EXPECT_EQ(p.meshes[b].sides, q.meshes[b].sides);
      EXPECT_EQ(p.meshes[b].ve, q.meshes[b].ve);
      EXPECT_EQ(p.meshes[b].vertices, q.meshes[b].vertices);
      EXPECT_EQ(p.history[b]->group_index, q.history[b]->group_index);
      EXPECT_EQ(p.history[b]->occurrences, q.history[b]->occurrences);
    }
  }
}

// One level on a 122,880-edge sphere: fast, and the groups stay linear in size.
TEST(MeshPool, LargeMeshPoolsOneLevelQuickly) {
  const std::vector<mesh::MeshTopology> meshes{topology(icosphere(6))};
  const int64_t E = meshes[0].num_edges();
  ASSERT_EQ(E, 122880);
  const Tensor x = random_tensor({1, E, 16}, DType::F32, 10);
  for (PoolMode mode : {PoolMode::parity, PoolMode::exact}) {
    const auto start = std::chrono::steady_clock::now();
    const mesh::PoolResult r = mesh::mesh_pool(x, meshes, 90000, {mode});
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("[ info ] %s: 122880 -> %lld edges in %.3f s, %zu group entries\n", mode_name(mode),
                static_cast<long long>(r.meshes[0].num_edges()), seconds, r.history[0]->group_index.size());
    EXPECT_LT(seconds, 5.0);
    EXPECT_LT(r.history[0]->group_index.size(), static_cast<size_t>(2 * E));
    expect_level_ok(meshes[0], r, 0, 90000);
  }
}
