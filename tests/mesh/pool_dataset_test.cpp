// MeshPool / MeshUnpool on every mesh of the shared MeshCNN datasets, at the
// reference's pool resolutions (its scripts/*/train.sh): each level reaches its target
// and keeps a consistent edge table, in both modes, and unpooling gives back
// every level's neighbour table. Some inputs are not manifold everywhere (a few
// human_seg and COSEG meshes have a pinched vertex, a few aliens are open):
// pooling never adds a pinch (parity mode on an open mesh may, as the
// reference does) and keeps the Euler characteristic away from them. The first
// level is keyed by the 5 input features, later ones by the pooled features.
// COSEG chairs have no reference configuration: vases-like levels, the last at
// 360 (0139, a genus-1 chair, cannot reach 300 with these keys).
#include <gtest/gtest.h>

#include <chrono>

#include "geograd/mesh/meshcnn_prepare.h"
#include "geograd/mesh/mesh_unpool.h"
#include "geograd/models/dataset.h"
#include "mesh/mesh_fixtures.h"
#include "mesh/pool_fixtures.h"

using namespace geograd;
using namespace geograd::testing;
using mesh::PoolMode;

namespace {

struct Dataset {
  const char* name;
  bool segmentation;
  int64_t ninput_edges;
  std::vector<int64_t> pool_res;
};

std::vector<std::string> mesh_paths(const Dataset& d, const std::string& root) {
  std::vector<std::string> paths;
  for (const char* split : {"train", "test"}) {
    const models::Dataset set =
        d.segmentation ? models::list_segmentation(root, split) : models::list_classification(root, split);
    for (const models::Sample& s : set.samples) paths.push_back(s.path);
  }
  return paths;
}

void pool_dataset(const Dataset& d) {
  const std::string root = shared_dataset(d.name);
  if (root.empty()) GTEST_SKIP() << "shared data not found under " << GEOGRAD_SHARED_DATA;
  const std::vector<std::string> paths = mesh_paths(d, root);
  ASSERT_FALSE(paths.empty());
  const int64_t B = static_cast<int64_t>(paths.size()), E = d.ninput_edges;
  std::vector<mesh::MeshTopology> level0(paths.size());
  Tensor x0 = Tensor::zeros(Shape{B, E, 5}, DType::F32);
  int64_t pinched_meshes = 0;
  std::vector<bool> open(paths.size());
  for (int64_t b = 0; b < B; ++b) {
    const mesh::PreparedMesh p = mesh::prepare_mesh(paths[b]);
    ASSERT_LE(p.num_edges(), E) << paths[b];
    level0[b] = mesh::make_topology(p.mesh);
    open[b] = std::count(level0[b].gemm.begin(), level0[b].gemm.end(), -1) > 0;
    ASSERT_EQ(mesh::check_topology(level0[b]), "");
    pinched_meshes += mesh::pinched_vertices(level0[b]) > 0;
    std::copy(p.features.begin(), p.features.end(), x0.data<float>() + b * E * 5);
  }
  for (PoolMode mode : {PoolMode::parity, PoolMode::exact}) {
    SCOPED_TRACE(mode == PoolMode::parity ? "parity" : "exact");
    std::vector<mesh::MeshTopology> level = level0;
    std::vector<Tensor> gemms{mesh::gemm_table(level0, E)};
    std::vector<std::vector<std::shared_ptr<const mesh::PoolHistory>>> history;
    Tensor x = x0;
    int64_t collapses = 0, triplets = 0, created_pinches = 0;
    for (int64_t target : d.pool_res) {
      const mesh::PoolResult r = mesh::mesh_pool(x, level, target, {mode});
      for (int64_t b = 0; b < B; ++b) {
        const mesh::MeshTopology& t = r.meshes[b];
        ASSERT_EQ(mesh::check_topology(t), "") << target;
        // A pinched input vertex can stay pinched or be resolved (by removing
        // one of its cones), which changes the Euler characteristic; elsewhere
        // pooling keeps both.
        const int64_t pinched = mesh::pinched_vertices(t), pinched_before = mesh::pinched_vertices(level[b]);
        if (mode == PoolMode::exact || !open[b]) EXPECT_LE(pinched, pinched_before) << t.source << " " << target;
        created_pinches += std::max<int64_t>(0, pinched - pinched_before);
        if (pinched_before == 0)
          EXPECT_EQ(mesh::euler_characteristic(t), mesh::euler_characteristic(level[b])) << t.source << " " << target;
        EXPECT_LE(t.num_edges(), target) << t.source;
        EXPECT_GE(t.num_edges(), std::min(target, level[b].num_edges()) - 2) << t.source;
        collapses += r.history[b]->collapses;
        triplets += r.history[b]->triplet_removals;
      }
      history.push_back(r.history);
      gemms.push_back(r.gemm());
      level = r.meshes;
      x = r.x;
    }
    std::printf("[ info ] %s %s: %lld meshes (%lld open, %lld with a pinched vertex): %lld collapses, "
                "%lld valence-3 removals, %lld pinches created\n",
                d.name, mode == PoolMode::parity ? "parity" : "exact", static_cast<long long>(B),
                static_cast<long long>(std::count(open.begin(), open.end(), true)),
                static_cast<long long>(pinched_meshes), static_cast<long long>(collapses),
                static_cast<long long>(triplets), static_cast<long long>(created_pinches));
    for (size_t k = d.pool_res.size(); k-- > 0;) {
      const mesh::UnpoolResult u = mesh::mesh_unpool(x, history[k], k == 0 ? E : d.pool_res[k - 1]);
      ASSERT_EQ(std::memcmp(u.gemm.raw_data(), gemms[k].raw_data(), u.gemm.nbytes()), 0) << "level " << k;
      x = u.x;
    }
  }
}

}  // namespace

TEST(PoolDatasets, Shrec16) { pool_dataset({"shrec_16", false, 750, {600, 450, 300, 180}}); }
TEST(PoolDatasets, Cubes) { pool_dataset({"cubes", false, 750, {600, 450, 300, 210}}); }
TEST(PoolDatasets, HumanSeg) { pool_dataset({"human_seg", true, 2280, {1800, 1350, 600}}); }
TEST(PoolDatasets, CosegAliens) { pool_dataset({"coseg_aliens", true, 2280, {1800, 1350, 600}}); }
TEST(PoolDatasets, CosegVases) { pool_dataset({"coseg_vases", true, 1500, {1050, 600, 300}}); }
TEST(PoolDatasets, CosegChairs) { pool_dataset({"coseg_chairs", true, 1500, {1050, 600, 360}}); }

// A real 100k-edge mesh (the Stanford bunny: 104,288 edges, holes, isolated
// vertices) through one level: seconds at most, memory linear in E.
TEST(PoolDatasets, StanfordBunnyOneLevel) {
  const std::string root = shared_dataset("common-3d-test-models");
  if (root.empty()) GTEST_SKIP() << "shared data not found under " << GEOGRAD_SHARED_DATA;
  const mesh::PreparedMesh p = mesh::prepare_mesh(root + "/data/stanford-bunny.obj");
  const std::vector<mesh::MeshTopology> in{mesh::make_topology(p.mesh)};
  const int64_t E = in[0].num_edges();
  ASSERT_GT(E, 100000);
  Tensor x = Tensor::zeros(Shape{1, E, 5}, DType::F32);
  std::copy(p.features.begin(), p.features.end(), x.data<float>());
  for (PoolMode mode : {PoolMode::parity, PoolMode::exact}) {
    const auto start = std::chrono::steady_clock::now();
    const mesh::PoolResult r = mesh::mesh_pool(x, in, 78000, {mode});
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const mesh::PoolHistory& h = *r.history[0];
    std::printf("[ info ] bunny %s: %lld -> %lld edges in %.3f s (%lld collapses, %lld valence-3 removals), "
                "%zu group entries\n", mode == PoolMode::parity ? "parity" : "exact", static_cast<long long>(E),
                static_cast<long long>(h.edges_after), seconds, static_cast<long long>(h.collapses),
                static_cast<long long>(h.triplet_removals), h.group_index.size());
    EXPECT_LT(seconds, 5.0);
    EXPECT_LE(h.edges_after, 78000);
    EXPECT_GE(h.edges_after, 77998);
    EXPECT_LT(h.group_index.size(), static_cast<size_t>(2 * E));
    EXPECT_EQ(mesh::check_topology(r.meshes[0]), "");
  }
}
