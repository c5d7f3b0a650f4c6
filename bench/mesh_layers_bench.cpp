// MeshCNN's layers alone, at the human_seg U-Net's shapes (batch 12 of the first
// training meshes, padded to 2280 edges; levels 2280 -> 1800 -> 1350 -> 600):
//   mesh_conv     forward, and forward + backward (dx, dW, db), C -> C per level
//                 (and the first layer, 5 -> 32)
//   mesh_pool     one level (priorities, collapses, group means), with backward
//   mesh_unpool   one level back, with backward
//   pool_bunny    one level of the 104,288-edge Stanford bunny -> 78,000 edges
// bench/peer/bench_meshcnn_layers_ref.py times the reference's layers (plain
// PyTorch, the reference's algorithms) on the same meshes and shapes.
#include <memory>

#include "bench_util.h"
#include "geograd/autograd/grad_mode.h"
#include "geograd/mesh/mesh_conv.h"
#include "geograd/mesh/mesh_unpool.h"
#include "geograd/mesh/meshcnn_prepare.h"
#include "geograd/models/dataset.h"

namespace {

using namespace geograd;

constexpr int64_t kBatch = 12;
const int64_t kRows[] = {2280, 1800, 1350, 600};
const int64_t kChannels[] = {32, 64, 128, 256};

struct Levels {
  std::vector<std::vector<mesh::MeshTopology>> meshes;  // per level
  std::vector<Tensor> gemm;                              // per level, (B, rows, 4)
  std::vector<std::vector<std::shared_ptr<const mesh::PoolHistory>>> history;  // level i -> i+1
};

const Levels& human_levels() {
  static const Levels levels = [] {
    Levels l;
    const models::Dataset d =
        models::list_segmentation(std::string(GEOGRAD_SHARED_DATA) + "/human_seg", "train");
    std::vector<mesh::MeshTopology> level;
    for (int64_t b = 0; b < kBatch; ++b) level.push_back(mesh::make_topology(mesh::prepare_mesh(d.samples[b].path).mesh));
    manual_seed(3);
    for (int i = 0; i < 4; ++i) {
      l.meshes.push_back(level);
      l.gemm.push_back(mesh::gemm_table(level, kRows[i]));
      if (i == 3) break;
      const Tensor x = Tensor::normal({kBatch, kRows[i], kChannels[i]}, 0, 1);
      mesh::PoolResult r = mesh::mesh_pool(x, level, kRows[i + 1]);
      l.history.push_back(r.history);
      level = r.meshes;
    }
    return l;
  }();
  return levels;
}

void conv(benchmark::State& state, bool backward) {
  const int level = static_cast<int>(state.range(0));
  const bool first = state.range(1) != 0;
  const int64_t E = kRows[level], C = first ? 5 : kChannels[level], O = kChannels[level];
  const Tensor& gemm = human_levels().gemm[level];
  manual_seed(4);
  Tensor x = Tensor::normal({kBatch, E, C}, 0, 1), w = Tensor::normal({O, 5 * C}, 0, 0.02),
         b = Tensor::normal({O}, 0, 0.02), seed = Tensor::normal({kBatch, E, O}, 0, 1);
  if (backward)
    for (Tensor* t : {&x, &w, &b}) t->set_requires_grad();
  state.SetLabel("B=12 E=" + std::to_string(E) + " C=" + std::to_string(C) + " O=" + std::to_string(O));
  const bench::NoiseProbe probe;
  for (auto _ : state) {
    if (backward) {
      for (Tensor* t : {&x, &w, &b}) t->zero_grad();
      mesh::mesh_conv(x, gemm, w, b).backward(seed);
    } else {
      NoGradGuard no_grad;
      benchmark::DoNotOptimize(mesh::mesh_conv(x, gemm, w, b).raw_data());
    }
  }
  bench::report_common(state, probe);
  bench::set_flop_counter(state, 2.0 * kBatch * E * 5 * C * O * (backward ? 3 : 1));
}

void pool(benchmark::State& state, bool backward) {
  const int level = static_cast<int>(state.range(0));
  const Levels& l = human_levels();
  manual_seed(5);
  Tensor x = Tensor::normal({kBatch, kRows[level], kChannels[level]}, 0, 1);
  const Tensor seed = Tensor::normal({kBatch, kRows[level + 1], kChannels[level]}, 0, 1);
  if (backward) x.set_requires_grad();
  state.SetLabel(std::to_string(kRows[level]) + " -> " + std::to_string(kRows[level + 1]) +
                 " C=" + std::to_string(kChannels[level]));
  const bench::NoiseProbe probe;
  for (auto _ : state) {
    if (backward) {
      x.zero_grad();
      mesh::mesh_pool(x, l.meshes[level], kRows[level + 1]).x.backward(seed);
    } else {
      NoGradGuard no_grad;
      benchmark::DoNotOptimize(mesh::mesh_pool(x, l.meshes[level], kRows[level + 1]).x.raw_data());
    }
  }
  bench::report_common(state, probe);
}

void unpool(benchmark::State& state) {
  const int level = static_cast<int>(state.range(0));
  const Levels& l = human_levels();
  manual_seed(6);
  Tensor x = Tensor::normal({kBatch, kRows[level + 1], kChannels[level]}, 0, 1).set_requires_grad();
  const Tensor seed = Tensor::normal({kBatch, kRows[level], kChannels[level]}, 0, 1);
  state.SetLabel(std::to_string(kRows[level + 1]) + " -> " + std::to_string(kRows[level]) +
                 " C=" + std::to_string(kChannels[level]));
  const bench::NoiseProbe probe;
  for (auto _ : state) {
    x.zero_grad();
    mesh::mesh_unpool(x, l.history[level], kRows[level]).x.backward(seed);
  }
  bench::report_common(state, probe);
}

void BM_mesh_conv_fwd(benchmark::State& s) { conv(s, false); }
void BM_mesh_conv_fwd_bwd(benchmark::State& s) { conv(s, true); }
void BM_mesh_pool_fwd(benchmark::State& s) { pool(s, false); }
void BM_mesh_pool_fwd_bwd(benchmark::State& s) { pool(s, true); }
void BM_mesh_unpool_fwd_bwd(benchmark::State& s) { unpool(s); }

void BM_mesh_pool_bunny(benchmark::State& state) {
  const std::vector<mesh::MeshTopology> bunny{mesh::make_topology(
      mesh::prepare_mesh(std::string(GEOGRAD_SHARED_DATA) + "/common-3d-test-models/data/stanford-bunny.obj").mesh)};
  manual_seed(7);
  const Tensor x = Tensor::normal({1, bunny[0].num_edges(), 16}, 0, 1);
  const mesh::PoolMode mode = state.range(0) == 0 ? mesh::PoolMode::parity : mesh::PoolMode::exact;
  state.SetLabel(std::to_string(bunny[0].num_edges()) + " -> 78000 edges, " +
                 (mode == mesh::PoolMode::parity ? "parity" : "exact"));
  const bench::NoiseProbe probe;
  NoGradGuard no_grad;
  for (auto _ : state) benchmark::DoNotOptimize(mesh::mesh_pool(x, bunny, 78000, {mode}).x.raw_data());
  bench::report_common(state, probe);
}

void conv_args(benchmark::internal::Benchmark* b) {
  b->Args({0, 1});
  for (int level = 0; level < 4; ++level) b->Args({level, 0});
}

}  // namespace

BENCHMARK(BM_mesh_conv_fwd)->Apply(conv_args)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_mesh_conv_fwd_bwd)->Apply(conv_args)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_mesh_pool_fwd)->DenseRange(0, 2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_mesh_pool_fwd_bwd)->DenseRange(0, 2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_mesh_unpool_fwd_bwd)->DenseRange(0, 2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_mesh_pool_bunny)->DenseRange(0, 1)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
