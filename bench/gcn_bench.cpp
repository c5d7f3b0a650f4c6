// A 3-layer GCN (16 -> 64 -> 64 -> 8, ReLU between) on the vertex graph of a real
// 10k-vertex mesh (common-3d-test-models' rocker-arm, 10,044 vertices), the
// workload of issue 21 (bench/peer/bench_gcn_mesh.py times PyG's GCNConv and a
// torch.sparse.mm CSR version on the same graph, features and labels), or of the
// mesh file GCN_BENCH_MESH names (run_graph_bench.sh: the icosphere of
// ../shared/bench/peers/bench_gcn.py, written by trimesh):
//   gcn3_fwd          forward only (no graph recorded)
//   gcn3_fwd_bwd      forward + cross-entropy over all vertices + backward,
//                     A_hat = gcn_norm(graph) computed once (as the torch CSR version)
//   gcn3_fwd_bwd_norm the same with gcn_norm inside every step (as PyG's GCNConv
//                     without cached=True)
#include <cstdlib>
#include <memory>

#include "bench_util.h"
#include "geograd/autograd/grad_mode.h"
#include "geograd/core/random.h"
#include "geograd/graph/gcn_conv.h"
#include "geograd/graph/operators.h"
#include "geograd/io/mesh_io.h"
#include "geograd/ops/elementwise.h"
#include "geograd/ops/loss.h"

namespace {

using namespace geograd;

const graph::CsrGraph& mesh_graph() {
  static const graph::CsrGraph g = [] {
    const char* path = std::getenv("GCN_BENCH_MESH");
    const io::TriangleSoup m = io::read_mesh(
        path && *path ? std::string(path) : std::string(GEOGRAD_SHARED_DATA) + "/common-3d-test-models/data/rocker-arm.obj");
    return graph::mesh_vertex_graph(m.num_vertices(), m.faces);
  }();
  return g;
}

struct Gcn3 : nn::Module {
  Gcn3() {
    const int64_t dims[] = {16, 64, 64, 8};
    for (int i = 0; i < 3; ++i)
      layers[i] = register_module("conv" + std::to_string(i), std::make_shared<graph::GCNConv>(dims[i], dims[i + 1]));
  }
  Tensor forward(Tensor x, const graph::CsrGraph& a_hat) {
    for (int i = 0; i < 3; ++i) {
      x = layers[i]->forward(x, a_hat);
      if (i < 2) x = relu(x);
    }
    return x;
  }
  std::shared_ptr<graph::GCNConv> layers[3];
};

enum class Mode { Forward, ForwardBackward, ForwardBackwardWithNorm };

void gcn3(benchmark::State& state, Mode mode) {
  const graph::CsrGraph& g = mesh_graph();
  const int64_t N = g.num_nodes();
  manual_seed(3);
  Gcn3 net;
  const Tensor x = Tensor::normal({N, 16}, 0, 1);
  std::vector<int32_t> labels(N);
  Rng rng(4);
  for (int32_t& l : labels) l = static_cast<int32_t>(rng.next() % 8);
  const Tensor y = Tensor::from_vector(labels, Shape{N});
  const graph::CsrGraph a_hat = graph::gcn_norm(g);
  state.SetLabel(std::to_string(N) + " vertices, " + std::to_string(g.num_edges()) + " directed edges");
  const bench::NoiseProbe probe;
  for (auto _ : state) {
    if (mode == Mode::Forward) {
      NoGradGuard no_grad;
      benchmark::DoNotOptimize(net.forward(x, a_hat).raw_data());
      continue;
    }
    net.zero_grad();
    cross_entropy(net.forward(x, mode == Mode::ForwardBackwardWithNorm ? graph::gcn_norm(g) : a_hat), y).backward();
  }
  bench::report_common(state, probe);
}

void BM_gcn3_fwd(benchmark::State& s) { gcn3(s, Mode::Forward); }
void BM_gcn3_fwd_bwd(benchmark::State& s) { gcn3(s, Mode::ForwardBackward); }
void BM_gcn3_fwd_bwd_norm(benchmark::State& s) { gcn3(s, Mode::ForwardBackwardWithNorm); }

}  // namespace

BENCHMARK(BM_gcn3_fwd)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_gcn3_fwd_bwd)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_gcn3_fwd_bwd_norm)->UseRealTime()->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
