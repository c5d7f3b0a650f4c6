// CsrGraph and its builders: mesh vertex graphs, kNN graphs, edge lists, batches.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "geograd/graph/csr.h"
#include "geograd/io/mesh_io.h"
#include "graph/graph_test_util.h"

using namespace geograd;
using namespace geograd::graph;

namespace {
using Edges = std::vector<std::pair<int32_t, int32_t>>;  // (target, source)
}

TEST(CsrGraph, MeshVertexGraphIsSymmetricWithoutDuplicatesOrLoops) {
  // Two triangles sharing edge 1-2, and a degenerate face (0, 0, 3) that adds only 0-3.
  const CsrGraph g = mesh_vertex_graph(4, {0, 1, 2, 2, 1, 3, 0, 0, 3});
  const Edges want = {{0, 1}, {0, 2}, {0, 3}, {1, 0}, {1, 2}, {1, 3}, {2, 0}, {2, 1}, {2, 3}, {3, 0}, {3, 1}, {3, 2}};
  EXPECT_EQ(g.edge_list(), want);
  EXPECT_EQ(g.offsets().to_vector<int32_t>(), (std::vector<int32_t>{0, 3, 6, 9, 12}));
  EXPECT_FALSE(g.values().defined());
}

TEST(CsrGraph, MeshVertexGraphOfARealMeshHasEulersEdgeCount) {
  const io::TriangleSoup mesh = io::read_mesh(std::string(GEOGRAD_REPO_DATA) + "/shrec_16_mini/alien/test/T124.obj");
  const CsrGraph g = mesh_vertex_graph(mesh.num_vertices(), mesh.faces);
  // A closed triangle mesh: E = 3F / 2 undirected edges, each in both directions.
  EXPECT_EQ(g.num_edges(), 3 * mesh.num_faces());
  const auto edges = g.edge_list();
  const std::set<std::pair<int32_t, int32_t>> all(edges.begin(), edges.end());
  for (const auto& [t, s] : edges) {
    EXPECT_NE(t, s);
    EXPECT_TRUE(all.count({s, t})) << s << " -> " << t << " has no reverse";
  }
}

TEST(CsrGraph, MeshVertexGraphRefusesAnOutOfRangeVertex) {
  EXPECT_THROW(mesh_vertex_graph(3, {0, 1, 3}), ShapeError);
  EXPECT_THROW(mesh_vertex_graph(3, {0, 1}), ShapeError);
}

TEST(CsrGraph, KnnGraphPointsFromNeighbourToCentreDroppingSelfAndRepeats) {
  // Point 2 lists itself and neighbour 0 twice.
  const Tensor idx = Tensor::from_vector<int32_t>({0, 1, 2, 1, 0, 2, 2, 0, 0}, Shape{3, 3});
  EXPECT_EQ(knn_graph(idx).edge_list(), (Edges{{0, 1}, {0, 2}, {1, 0}, {1, 2}, {2, 0}}));
  EXPECT_EQ(knn_graph(idx, true).edge_list(), (Edges{{0, 0}, {0, 1}, {0, 2}, {1, 0}, {1, 1}, {1, 2}, {2, 0}, {2, 2}}));
  EXPECT_THROW(knn_graph(Tensor::from_vector<int32_t>({0, 3}, Shape{2, 1})), ShapeError);
  EXPECT_THROW(knn_graph(Tensor::zeros(Shape{2, 1})), ShapeError);  // float, not int32
}

TEST(CsrGraph, FromEdgesSortsEntriesAndCarriesTheirValues) {
  const Tensor v = Tensor::from_vector<double>({10, 20, 30, 40}, Shape{4});
  const CsrGraph g = from_edges(3, {2, 0, 2, 0}, {1, 2, 0, 1}, v);
  EXPECT_EQ(g.edge_list(), (Edges{{0, 1}, {0, 2}, {2, 0}, {2, 1}}));
  EXPECT_EQ(g.values().to_vector<double>(), (std::vector<double>{40, 20, 30, 10}));
  EXPECT_THROW(from_edges(3, {0, 0}, {1, 1}), ShapeError);  // repeated edge
  EXPECT_THROW(from_edges(3, {0}, {3}), ShapeError);
  EXPECT_THROW(from_edges(3, {0}, {1}, Tensor::ones(Shape{2})), ShapeError);
}

TEST(CsrGraph, ConstructorRefusesBadArrays) {
  EXPECT_NO_THROW(CsrGraph(2, {0, 1, 2}, {1, 0}));
  EXPECT_THROW(CsrGraph(2, {0, 2, 2}, {1, 0}), ShapeError);      // columns descend in row 0
  EXPECT_THROW(CsrGraph(2, {0, 1, 1}, {1, 0}), ShapeError);      // offsets end before E
  EXPECT_THROW(CsrGraph(2, {0, 1, 2}, {1, 2}), ShapeError);      // column out of range
  EXPECT_THROW(CsrGraph(2, {0, 1, 2}, {1, 0}, Tensor::ones(Shape{3})), ShapeError);
}

TEST(CsrGraph, TransposeOrderListsEachColumnsEntriesByRow) {
  const CsrGraph g = from_edges(4, {0, 0, 1, 2, 3, 3}, {1, 3, 3, 1, 0, 1});
  const auto edges = g.edge_list();
  const std::vector<int32_t> toff = g.transpose_offsets().to_vector<int32_t>(),
                             tent = g.transpose_entries().to_vector<int32_t>();
  ASSERT_EQ(toff.size(), 5u);
  int64_t seen = 0;
  for (int32_t j = 0; j < 4; ++j) {
    int32_t last_row = -1;
    for (int32_t p = toff[j]; p < toff[j + 1]; ++p, ++seen) {
      EXPECT_EQ(edges[tent[p]].second, j);
      EXPECT_GT(edges[tent[p]].first, last_row);
      last_row = edges[tent[p]].first;
    }
  }
  EXPECT_EQ(seen, g.num_edges());
}

TEST(CsrGraph, BatchIsBlockDiagonalWithAGraphIdPerNode) {
  const CsrGraph a = from_edges(2, {0, 1}, {1, 0}, Tensor::from_vector<float>({1, 2}, Shape{2}));
  const CsrGraph b = from_edges(3, {0, 2, 2}, {2, 0, 1}, Tensor::from_vector<float>({3, 4, 5}, Shape{3}));
  const GraphBatch batched = batch({a, b});
  EXPECT_EQ(batched.graph.num_nodes(), 5);
  EXPECT_EQ(batched.graph.edge_list(), (Edges{{0, 1}, {1, 0}, {2, 4}, {4, 2}, {4, 3}}));
  EXPECT_EQ(batched.graph.values().to_vector<float>(), (std::vector<float>{1, 2, 3, 4, 5}));
  EXPECT_EQ(batched.graph_id.to_vector<int32_t>(), (std::vector<int32_t>{0, 0, 1, 1, 1}));
  EXPECT_EQ(batched.node_offsets, (std::vector<int64_t>{0, 2, 5}));
  EXPECT_THROW(batch({a, b.with_values(Tensor())}), ShapeError);  // values on one graph only
  EXPECT_EQ(batch({}).graph.num_nodes(), 0);
}
