// MeshUnpool: the finer neighbour tables come back exactly, level by level;
// the reference's weights (survivors weight 1, removed edges divided by the
// unclamped occurrences) checked by hand for one collapse and one valence-3
// removal; and its input errors.
#include <gtest/gtest.h>

#include "geograd/mesh/mesh_unpool.h"
#include "mesh/pool_fixtures.h"

using namespace geograd;
using namespace geograd::testing;

namespace {

bool same(const Tensor& a, const Tensor& b) {
  return a.shape() == b.shape() && a.dtype() == b.dtype() && std::memcmp(a.raw_data(), b.raw_data(), a.nbytes()) == 0;
}

// Row r of a (1, rows, 2) float64 tensor.
std::array<double, 2> row(const Tensor& x, int64_t r) { return {x.data<double>()[2 * r], x.data<double>()[2 * r + 1]}; }

int64_t new_index(const mesh::PoolHistory& h, int32_t old_id) {
  return std::find(h.kept.begin(), h.kept.end(), old_id) - h.kept.begin();
}

}  // namespace

TEST(MeshUnpool, RestoresTheNeighbourTablesLevelByLevel) {
  const auto level0 = topologies({icosphere(3), torus(24, 16), with_valence3(icosphere(3), 2)});
  const int64_t rows0 = 1923;
  const std::vector<int64_t> targets{1500, 1100, 700};
  std::vector<Tensor> gemms{mesh::gemm_table(level0, rows0)};
  std::vector<std::vector<std::shared_ptr<const mesh::PoolHistory>>> history;
  std::vector<mesh::MeshTopology> level = level0;
  Tensor x = random_tensor({3, rows0, 4}, DType::F32, 1);
  for (int64_t target : targets) {
    mesh::PoolResult r = mesh::mesh_pool(x, level, target);
    history.push_back(r.history);
    gemms.push_back(r.gemm());
    level = r.meshes;
    x = r.x;
  }
  for (size_t k = targets.size(); k-- > 0;) {
    const int64_t rows = k == 0 ? rows0 : targets[k - 1];
    const mesh::UnpoolResult u = mesh::mesh_unpool(x, history[k], rows);
    EXPECT_TRUE(same(u.gemm, gemms[k])) << "level " << k;
    ASSERT_EQ(u.x.shape(), Shape({3, rows, 4}));
    x = u.x;
  }
}

TEST(MeshUnpool, SurvivorsGetTheirPooledValueBackRemovedEdgesLessThanAll) {
  const auto meshes = topologies({icosphere(3), torus(24, 16)});
  const Tensor x = random_tensor({2, 1920, 3}, DType::F64, 2);
  const mesh::PoolResult r = mesh::mesh_pool(x, meshes, 1200);
  const mesh::UnpoolResult u = mesh::mesh_unpool(r.x, r.history, 1920);
  for (int64_t b = 0; b < 2; ++b) {
    const mesh::PoolHistory& h = *r.history[b];
    const mesh::EdgeMap m = mesh::unpool_map(h);
    std::vector<bool> survived(static_cast<size_t>(h.edges_before), false);
    for (size_t i = 0; i < h.kept.size(); ++i) {
      survived[h.kept[i]] = true;
      for (int64_t c = 0; c < 3; ++c)
        EXPECT_EQ(u.x.data<double>()[(b * 1920 + h.kept[i]) * 3 + c], r.x.data<double>()[(b * 1200 + i) * 3 + c]);
    }
    int64_t removed = 0;
    for (int64_t j = 0; j < h.edges_before; ++j) {
      double total = 0;
      for (int32_t k = m.offset[j]; k < m.offset[j + 1]; ++k) total += m.weight[k];
      if (survived[j]) {
        EXPECT_EQ(total, 1.0) << j;
      } else {
        ++removed;
        EXPECT_GT(total, 0.0) << j;
        EXPECT_LT(total, 1.0) << j;
      }
    }
    EXPECT_EQ(removed, h.edges_before - h.edges_after);
    for (int64_t j = h.edges_before; j < 1920; ++j) EXPECT_EQ(u.x.data<double>()[(b * 1920 + j) * 3], 0.0);
  }
}

// One collapse of e (a, b | c, d): groups {a, b, e}, {c, d, e}; occurrences b, d: 2, e: 3.
TEST(MeshUnpool, WeightsOfOneCollapseByHand) {
  const std::vector<mesh::MeshTopology> in{topology(icosphere(2))};
  const mesh::MeshTopology& t = in[0];
  const int32_t e = 77, a = t.gemm[4 * e], b = t.gemm[4 * e + 1], c = t.gemm[4 * e + 2], d = t.gemm[4 * e + 3];
  const Tensor x = keyed_features(480, {{e, {0.1, 0.2}}});
  const mesh::PoolResult r = mesh::mesh_pool(x, in, 477);
  const mesh::PoolHistory& h = *r.history[0];
  const int64_t ia = new_index(h, a), ic = new_index(h, c);
  for (int k = 0; k < 2; ++k) {
    EXPECT_NEAR(row(r.x, ia)[k], (row(x, a)[k] + row(x, b)[k] + row(x, e)[k]) / 3, 1e-15);
    EXPECT_NEAR(row(r.x, ic)[k], (row(x, c)[k] + row(x, d)[k] + row(x, e)[k]) / 3, 1e-15);
  }
  const Tensor y = mesh::mesh_unpool(r.x, r.history, 480).x;
  for (int k = 0; k < 2; ++k) {
    EXPECT_NEAR(row(y, e)[k], (row(r.x, ia)[k] + row(r.x, ic)[k]) / 3, 1e-15);
    EXPECT_NEAR(row(y, b)[k], row(r.x, ia)[k] / 2, 1e-15);
    EXPECT_NEAR(row(y, d)[k], row(r.x, ic)[k] / 2, 1e-15);
    EXPECT_EQ(row(y, a)[k], row(r.x, ia)[k]);
  }
}

// Removing the valence-3 vertex o of face (p, q, s): its edges po, qo, so go;
// pq takes {pq, po, qo}, ps takes {ps, po, so}, qs takes {qs, qo, so}, and each
// removed edge was united twice (occurrence 3).
TEST(MeshUnpool, WeightsOfOneValence3RemovalByHand) {
  const Soup soup = with_valence3(icosphere(2), 0);
  const std::vector<mesh::MeshTopology> in{topology(soup)};
  const mesh::MeshTopology& t = in[0];
  const int32_t p = soup.faces[0], q = soup.faces[1], s = soup.faces[soup.faces.size() - 3],
                o = static_cast<int32_t>(t.num_vertices() - 1);
  ASSERT_EQ(soup.faces[soup.faces.size() - 1], o);
  const int32_t pq = edge_between(t, p, q), ps = edge_between(t, p, s), qs = edge_between(t, q, s),
                po = edge_between(t, p, o), qo = edge_between(t, q, o), so = edge_between(t, s, o);
  const Tensor x = keyed_features(t.num_edges(), {{pq, {0.1, 0.0}}});
  const mesh::PoolResult r = mesh::mesh_pool(x, in, t.num_edges() - 3);
  const mesh::PoolHistory& h = *r.history[0];
  ASSERT_EQ(h.triplet_removals, 1);
  ASSERT_EQ(h.collapses, 0);
  for (int32_t dead : {po, qo, so}) EXPECT_EQ(h.occurrences[dead], 3.0);
  const int64_t ipq = new_index(h, pq), ips = new_index(h, ps), iqs = new_index(h, qs);
  const Tensor y = mesh::mesh_unpool(r.x, r.history, t.num_edges()).x;
  for (int k = 0; k < 2; ++k) {
    EXPECT_NEAR(row(r.x, ipq)[k], (row(x, pq)[k] + row(x, po)[k] + row(x, qo)[k]) / 3, 1e-15);
    EXPECT_NEAR(row(r.x, ips)[k], (row(x, ps)[k] + row(x, po)[k] + row(x, so)[k]) / 3, 1e-15);
    EXPECT_NEAR(row(y, po)[k], (row(r.x, ipq)[k] + row(r.x, ips)[k]) / 3, 1e-15);
    EXPECT_NEAR(row(y, qo)[k], (row(r.x, ipq)[k] + row(r.x, iqs)[k]) / 3, 1e-15);
    EXPECT_NEAR(row(y, so)[k], (row(r.x, ips)[k] + row(r.x, iqs)[k]) / 3, 1e-15);
  }
}

TEST(MeshUnpool, RejectsRecordsThatDoNotFit) {
  const auto meshes = topologies({icosphere(2)});
  const mesh::PoolResult r = mesh::mesh_pool(random_tensor({1, 480, 2}, DType::F32, 3), meshes, 300);
  EXPECT_THROW(mesh::mesh_unpool(r.x, r.history, 479), ShapeError);          // finer level had 480
  EXPECT_THROW(mesh::mesh_unpool(r.x, {r.history[0], r.history[0]}, 480), ShapeError);  // batch of 1
  EXPECT_THROW(mesh::mesh_unpool(random_tensor({1, 200, 2}, DType::F32, 4), r.history, 480), ShapeError);
}
