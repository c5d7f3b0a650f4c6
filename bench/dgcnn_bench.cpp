// DGCNN benchmarks, comparable with ../shared/bench/peers/bench_dgcnn.py (same
// shapes, same quantities):
//   edge_conv_{fused,unfused}_{train,fwd}: the last EdgeConv (B 16, N 1024, k 20,
//     C 128 -> 256) as the fused op, and as the reference's unfused form
//     (edge features + linear + BatchNorm + LeakyReLU + max, from existing ops);
//     train = forward + backward. "graph_MB" is what the recorded graph holds after
//     the forward pass (allocator live bytes minus those before: the activation
//     memory a training step keeps until backward), "peak_rss_MB" the process's
//     maximum resident set so far (monotone across benchmarks: run one with
//     --benchmark_filter for a clean number).
//   dgcnn_cls_train_step: batch 16, 1024 points, k 20, 40 classes; forward +
//     cal_loss-equivalent smoothed cross-entropy + backward + SGD (lr 0.1,
//     momentum 0.9, wd 1e-4), as the peer script; "knn_ms" is the kNN time of one
//     forward (the four graphs), "knn_share_pct" its share of the step.
//   dgcnn_cls_inference: batch 16, eval, no graph.
//   For both, "CPU" is the process CPU time (all threads) per iteration.
// Input as the peer: points on the unit sphere + 0.05 Gaussian noise, seeded.
// Threads: 2 unless GEOGRAD_NUM_THREADS says otherwise.
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdlib>

#include "bench_util.h"
#include "geograd/autograd/grad_mode.h"
#include "geograd/core/random.h"
#include "geograd/models/dgcnn/networks.h"
#include "geograd/models/pointcloud/train.h"
#include "geograd/ops/ops.h"
#include "geograd/optim/sgd.h"
#include "geograd/points/edge_conv.h"
#include "geograd/points/knn.h"
#include "geograd/tensor/allocator.h"

namespace {

using namespace geograd;
namespace mp = geograd::models::pointcloud;

constexpr int64_t B = 16, N = 1024, K = 20, C = 128, Cout = 256;

void use_threads() {
  if (!std::getenv("GEOGRAD_NUM_THREADS")) set_num_threads(2);
}

double peak_rss_mb() {
  rusage r{};
  getrusage(RUSAGE_SELF, &r);
  return static_cast<double>(r.ru_maxrss) / 1024.0;  // KiB on Linux
}

Tensor sphere_cloud(int64_t batch, int64_t points) {
  Tensor x = Tensor::normal({batch, points, 3}, 0, 1);
  float* p = x.data<float>();
  for (int64_t i = 0; i < batch * points; ++i) {
    const float n = std::sqrt(p[3 * i] * p[3 * i] + p[3 * i + 1] * p[3 * i + 1] + p[3 * i + 2] * p[3 * i + 2]);
    for (int d = 0; d < 3; ++d) p[3 * i + d] = p[3 * i + d] / n + 0.05f * static_cast<float>(global_rng().normal());
  }
  return x;
}

struct LayerInput {
  Tensor x, idx, weight;
  nn::BatchNorm bn{Cout};
  LayerInput() {
    manual_seed(0);
    x = Tensor::uniform({B, N, C}, -1, 1).set_requires_grad();
    idx = points::knn(x, K);
    weight = Tensor::uniform({Cout, 2 * C}, -0.06, 0.06).set_requires_grad();
  }
};

LayerInput& layer() {
  static LayerInput in;
  return in;
}

Tensor fused(LayerInput& in) { return points::edge_conv(in.x, in.idx, in.weight, in.bn); }

Tensor unfused(LayerInput& in) {
  Tensor y = linear(points::neighbour_offsets_and_centres(in.x, in.idx), in.weight);  // (B, N, K, Cout)
  y = in.bn(reshape(y, {B * N * K, Cout}));
  return max(reshape(leaky_relu(y, 0.2), {B, N, K, Cout}), {2});
}

template <class F>
void edge_conv_bench(benchmark::State& state, const F& f, bool train) {
  use_threads();
  LayerInput& in = layer();
  const Tensor seed = Tensor::ones({B, N, Cout});
  double graph_mb = 0;
  auto run = [&] {
    if (!train) {
      NoGradGuard no_grad;
      return f(in).numel();
    }
    const int64_t live0 = allocator_stats().live_bytes;
    const Tensor out = f(in);
    graph_mb = static_cast<double>(allocator_stats().live_bytes - live0) / (1 << 20);
    out.backward(seed);
    in.x.zero_grad();
    in.weight.zero_grad();
    return out.numel();
  };
  run();
  const bench::NoiseProbe probe;
  for (auto _ : state) benchmark::DoNotOptimize(run());
  bench::report_common(state, probe);
  if (train) state.counters["graph_MB"] = graph_mb;
  state.counters["peak_rss_MB"] = peak_rss_mb();
}

void BM_edge_conv_fused_train(benchmark::State& s) { edge_conv_bench(s, fused, true); }
void BM_edge_conv_unfused_train(benchmark::State& s) { edge_conv_bench(s, unfused, true); }
void BM_edge_conv_fused_fwd(benchmark::State& s) { edge_conv_bench(s, fused, false); }
void BM_edge_conv_unfused_fwd(benchmark::State& s) { edge_conv_bench(s, unfused, false); }

mp::PointModelConfig cls_config() {
  mp::PointModelConfig c;
  c.architecture = "dgcnn";
  c.num_classes = 40;
  c.k = static_cast<int>(K);
  return c;
}

// kNN time of one forward: the four graphs on features of the layers' widths.
double knn_ms_per_forward(const Tensor& xyz) {
  const auto t0 = std::chrono::steady_clock::now();
  int64_t sink = points::knn(xyz, K).numel();
  for (int64_t width : {64, 64, 128}) sink += points::knn(Tensor::uniform({B, N, width}, -1, 1), K).numel();
  benchmark::DoNotOptimize(sink);
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

void BM_dgcnn_cls_train_step(benchmark::State& state) {
  use_threads();
  manual_seed(0);
  models::dgcnn::DgcnnClassifier net(cls_config());
  optim::SGDOptions so;
  so.lr = 0.1, so.momentum = 0.9, so.weight_decay = 1e-4;
  optim::SGD sgd(net.parameters(), so);
  mp::PointBatch batch;
  batch.xyz = sphere_cloud(B, N);
  std::vector<int32_t> labels(B);
  for (auto& l : labels) l = static_cast<int32_t>(global_rng().below(40));
  const Tensor target = Tensor::from_vector(labels, {B});
  CrossEntropyOptions ce;
  ce.label_smoothing = mp::torch_label_smoothing(0.2, 40);
  auto step = [&] {
    sgd.zero_grad();
    const Tensor loss = cross_entropy(net.forward(batch), target, ce);
    loss.backward();
    sgd.step();
    return loss.item();
  };
  step();
  const bench::NoiseProbe probe;
  for (auto _ : state) benchmark::DoNotOptimize(step());
  bench::report_common(state, probe);
  const double knn_ms = knn_ms_per_forward(batch.xyz);
  state.counters["knn_ms"] = knn_ms;
  state.counters["n_params"] = static_cast<double>(net.num_parameters());
  state.counters["clouds/s"] = benchmark::Counter(static_cast<double>(B), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["peak_rss_MB"] = peak_rss_mb();
}

void BM_dgcnn_cls_inference(benchmark::State& state) {
  use_threads();
  manual_seed(0);
  models::dgcnn::DgcnnClassifier net(cls_config());
  net.eval();
  mp::PointBatch batch;
  batch.xyz = sphere_cloud(B, N);
  NoGradGuard no_grad;
  net.forward(batch);
  const bench::NoiseProbe probe;
  for (auto _ : state) benchmark::DoNotOptimize(net.forward(batch).numel());
  bench::report_common(state, probe);
  state.counters["clouds/s"] = benchmark::Counter(static_cast<double>(B), benchmark::Counter::kIsIterationInvariantRate);
}

}  // namespace

BENCHMARK(BM_edge_conv_fused_train)->UseRealTime()->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_edge_conv_fused_fwd)->UseRealTime()->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_edge_conv_unfused_train)->UseRealTime()->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_edge_conv_unfused_fwd)->UseRealTime()->Unit(benchmark::kMillisecond)->Iterations(3);
// CPU = the whole process's CPU time (all threads): on a loaded machine it moves
// far less than wall time, so before/after comparisons use it.
BENCHMARK(BM_dgcnn_cls_train_step)->UseRealTime()->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond)->MinTime(5.0);
BENCHMARK(BM_dgcnn_cls_inference)->UseRealTime()->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond)->MinTime(3.0);
BENCHMARK_MAIN();
