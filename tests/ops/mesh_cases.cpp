// Gradcheck cases of the MeshCNN layers: mesh_conv (closed and open meshes,
// padded rows, with and without bias), mesh_edge_map with the maps a real
// pooling level produces (group means and unpooling weights), and the
// mesh_pool / mesh_unpool composites end to end.
#include <memory>

#include "geograd/core/random.h"
#include "geograd/mesh/mesh_conv.h"
#include "geograd/mesh/mesh_pool.h"
#include "geograd/mesh/mesh_unpool.h"
#include "mesh/pool_fixtures.h"
#include "ops/gradcheck_cases.h"

namespace geograd::testing {

namespace {
using mesh::MeshTopology;

GradCase make(const std::string& op, const std::string& label, std::function<std::vector<Tensor>()> inputs,
              GradcheckFn f, bool composite = false) {
  GradCase c{op, label, std::move(inputs), std::move(f)};
  c.composite = composite;
  return c;
}

// A closed icosahedron (30 edges) and an open 3x2 grid (23 edges, padded to 30).
std::shared_ptr<const std::vector<MeshTopology>> conv_batch() {
  static const auto batch =
      std::make_shared<const std::vector<MeshTopology>>(std::vector<MeshTopology>{topology(icosphere(0)), topology(grid(3, 2))});
  return batch;
}

// One pooling level of a level-1 icosphere with a valence-3 vertex (123 edges -> 90),
// driven by fixed features: its history gives realistic group and unpool maps.
std::shared_ptr<const mesh::PoolResult> pooled() {
  static const auto result = [] {
    std::vector<MeshTopology> batch{topology(with_valence3(icosphere(1), 7))};
    Rng rng(7);
    Tensor x = Tensor::empty(Shape{1, batch[0].num_edges(), 3}, DType::F64);
    for (int64_t i = 0; i < x.numel(); ++i) x.data<double>()[i] = rng.uniform(-1, 1);
    return std::make_shared<const mesh::PoolResult>(mesh::mesh_pool(x, batch, 90));
  }();
  return result;
}
}  // namespace

void add_mesh_cases(std::vector<GradCase>& v) {
  const int64_t E = 30;
  auto conv_inputs = [E](int64_t C, int64_t O, bool bias) {
    return [=] {
      std::vector<Tensor> in{rand_input({2, E, C}), rand_input({O, 5 * C})};
      if (bias) in.push_back(rand_input({O}));
      return in;
    };
  };
  auto conv = [E](const std::vector<Tensor>& in) {
    const Tensor gemm = mesh::gemm_table(*conv_batch(), E);
    return mesh::mesh_conv(in[0], gemm, in[1], in.size() > 2 ? in[2] : Tensor());
  };
  v.push_back(make("mesh_conv", "mesh_conv_bias", conv_inputs(3, 4, true), conv));
  v.push_back(make("mesh_conv", "mesh_conv_nobias", conv_inputs(2, 3, false), conv));

  auto pool_x = [] { return std::vector<Tensor>{rand_input({1, pooled()->history[0]->edges_before, 3})}; };
  auto unpool_x = [] { return std::vector<Tensor>{rand_input({1, 92, 2})}; };  // 2 padded rows past the 90
  v.push_back(make("mesh_edge_map", "mesh_edge_map_group_mean", pool_x, [](const std::vector<Tensor>& in) {
    auto maps = std::make_shared<const mesh::EdgeMaps>(mesh::EdgeMaps{mesh::group_mean_map(*pooled()->history[0])});
    return mesh::mesh_edge_map(in[0], maps, 92);
  }));
  v.push_back(make("mesh_edge_map", "mesh_edge_map_unpool", unpool_x, [](const std::vector<Tensor>& in) {
    auto maps = std::make_shared<const mesh::EdgeMaps>(mesh::EdgeMaps{mesh::unpool_map(*pooled()->history[0])});
    return mesh::mesh_edge_map(in[0], maps, 130);
  }));
  // End to end; the collapse order depends on x, but random keys are far apart
  // compared with the finite-difference step, so the order does not change.
  v.push_back(make("mesh_pool", "mesh_pool", pool_x, [](const std::vector<Tensor>& in) {
    static const std::vector<MeshTopology> batch{topology(with_valence3(icosphere(1), 7))};
    return mesh::mesh_pool(in[0], batch, 90).x;
  }, true));
  v.push_back(make("mesh_unpool", "mesh_unpool", unpool_x, [](const std::vector<Tensor>& in) {
    return mesh::mesh_unpool(in[0], pooled()->history, 130).x;
  }, true));
}

}  // namespace geograd::testing
