// Golden tests of GCNConv, ChebConv (K = 3) and GATConv (2 heads, concatenated and
// averaged) against PyTorch Geometric 2.8.1 (tests/golden/make_graph_goldens.py):
// one forward and backward on the vertex graph of a shrec_16 mesh (250 vertices),
// built here by mesh_vertex_graph from the mesh file and checked against the
// generator's edge_index. PyG's state_dict loads as it is; the output, the loss and
// every gradient must match in float64 within 1e-9 (max-norm relative) and in
// float32 within the bounds golden_util.h derives from float64.
#include <gtest/gtest.h>

#include <functional>
#include <memory>

#include "geograd/graph/cheb_conv.h"
#include "geograd/graph/gat_conv.h"
#include "geograd/graph/gcn_conv.h"
#include "geograd/graph/operators.h"
#include "geograd/io/mesh_io.h"
#include "geograd/ops/elementwise.h"
#include "geograd/ops/reduce.h"
#include "golden/golden_util.h"

using namespace geograd;
using namespace geograd::graph;

namespace {

const std::string kMesh = std::string(GEOGRAD_REPO_DATA) + "/shrec_16_mini/alien/test/T124.obj";

CsrGraph mesh_graph() {
  const io::TriangleSoup mesh = io::read_mesh(kMesh);
  return mesh_vertex_graph(mesh.num_vertices(), mesh.faces);
}

// A layer with its forward on the file's graph: fn(x) -> output.
struct Layer {
  std::shared_ptr<nn::Module> module;
  std::function<Tensor(const Tensor&)> forward;
};

void check_layer(const std::function<Layer(DType)>& make, const std::string& file_name, DType dtype) {
  const io::TensorFile file = golden::read_golden(file_name);
  golden::check_step(file, dtype, 1e-9, [&](const io::TensorFile& f, DType dt, const golden::Judge& judge) {
    const auto& t = f.tensors;
    Layer layer = make(dt);
    layer.module->to(dt);
    layer.module->load_state(golden::with_prefix(f, "state."));  // strict
    layer.module->train();
    const Tensor x = t.at("input").to(dt).set_requires_grad();
    const Tensor out = layer.forward(x);
    const Tensor loss = sum(out * t.at("loss_weights").to(dt));
    loss.backward();
    golden::expect_close(out, t.at("output"), judge, "output");
    golden::expect_close(loss, t.at("loss"), judge, "loss");
    golden::expect_close(x.grad(), t.at("grad.input"), judge, "grad.input");
    golden::expect_model_matches(*layer.module, f, judge, "grad.", "buffer.", {"input"});
  });
}

Layer gcn(DType dt) {
  auto conv = std::make_shared<GCNConv>(6, 8);
  const CsrGraph a_hat = gcn_norm(mesh_graph(), dt);
  return {conv, [conv, a_hat](const Tensor& x) { return conv->forward(x, a_hat); }};
}

Layer cheb(DType dt) {
  auto conv = std::make_shared<ChebConv>(6, 8, 3);
  const CsrGraph l_scaled = scaled_laplacian(mesh_graph(), 2.0, dt);
  return {conv, [conv, l_scaled](const Tensor& x) { return conv->forward(x, l_scaled); }};
}

std::function<Layer(DType)> gat(bool concat) {
  return [concat](DType) {
    GATOptions o;
    o.heads = 2;
    o.concat = concat;
    auto conv = std::make_shared<GATConv>(6, 4, o);
    const CsrGraph looped = with_self_loops(mesh_graph());
    return Layer{conv, [conv, looped](const Tensor& x) { return conv->forward(x, looped); }};
  };
}

class GraphGolden : public ::testing::TestWithParam<DType> {};

}  // namespace

TEST(GraphGoldenFile, MeshVertexGraphIsTheGeneratorsEdgeIndex) {
  const CsrGraph g = mesh_graph();
  const std::vector<int64_t> ei = golden::read_golden("graph_gcn.safetensors").tensors.at("edge_index").to_vector<int64_t>();
  const int64_t E = static_cast<int64_t>(ei.size() / 2);
  ASSERT_EQ(g.num_edges(), E);
  const auto edges = g.edge_list();  // (target, source), the generator's order
  for (int64_t e = 0; e < E; ++e) {
    ASSERT_EQ(edges[e].second, ei[e]) << "source of edge " << e;
    ASSERT_EQ(edges[e].first, ei[E + e]) << "target of edge " << e;
  }
}

TEST_P(GraphGolden, GCNConv) { check_layer(gcn, "graph_gcn.safetensors", GetParam()); }
TEST_P(GraphGolden, ChebConvK3) { check_layer(cheb, "graph_cheb.safetensors", GetParam()); }
TEST_P(GraphGolden, GATConvTwoHeadsConcat) { check_layer(gat(true), "graph_gat_concat.safetensors", GetParam()); }
TEST_P(GraphGolden, GATConvTwoHeadsMean) { check_layer(gat(false), "graph_gat_mean.safetensors", GetParam()); }

INSTANTIATE_TEST_SUITE_P(PyG, GraphGolden, ::testing::Values(DType::F32, DType::F64),
                         [](const auto& info) { return std::string(dtype_name(info.param)); });
