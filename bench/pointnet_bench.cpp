// PointNet and PointNet++ SSG classification speed, on the shapes of the peer
// script /work/shared/bench/peers/bench_pointnet.py: 40 classes, 1024 points,
// points on a unit sphere plus N(0, 0.05^2) noise, Adam lr 1e-3.
//   pointnet_cls_train_step/<variant>   batch 32: forward + CE (+ 0.001 * the
//       feature-transform regulariser) + backward + Adam; variant 0 = no T-Nets
//       (the "vanilla" PointNet), 1 = input T-Net only, 2 = both T-Nets
//   pointnet_cls_inference/<variant>    batch 32, eval mode, no graph
//   pointnet2_ssg_train_step, pointnet2_ssg_inference   batch 16
#include <benchmark/benchmark.h>

#include <memory>

#include "bench_util.h"
#include "geograd/autograd/grad_mode.h"
#include "geograd/core/random.h"
#include "geograd/models/pointnet/pointnet.h"
#include "geograd/models/pointnet/pointnet2.h"
#include "geograd/ops/elementwise.h"
#include "geograd/ops/loss.h"
#include "geograd/ops/reduce.h"
#include "geograd/optim/adam.h"

using namespace geograd;
using namespace geograd::models::pointnet;
namespace pointcloud = geograd::models::pointcloud;

namespace {

constexpr int kClasses = 40, kPoints = 1024;

pointcloud::PointBatch sphere_batch(int64_t B) {
  manual_seed(2);
  Tensor p = Tensor::normal(Shape{B, kPoints, 3}, 0, 1);
  p = p / norm(p, {2}, true) + Tensor::normal(Shape{B, kPoints, 3}, 0, 0.05);
  pointcloud::PointBatch b;
  b.xyz = p.detach();
  return b;
}

Tensor labels(int64_t B) {
  std::vector<int32_t> y(static_cast<size_t>(B));
  for (int64_t i = 0; i < B; ++i) y[static_cast<size_t>(i)] = static_cast<int32_t>((i * 7) % kClasses);
  return Tensor::from_vector(y, Shape{B});
}

std::unique_ptr<pointcloud::PointNetwork> pointnet(int variant) {
  pointcloud::PointModelConfig c;
  c.architecture = "pointnet";
  c.num_classes = kClasses;
  c.feature_transform = variant == 2;
  PointNetOptions o;
  o.input_transform = variant >= 1;
  return std::make_unique<PointNetClassifier>(c, o);
}

std::unique_ptr<pointcloud::PointNetwork> pointnet2_ssg() {
  pointcloud::PointModelConfig c;
  c.architecture = "pointnet2_ssg";
  c.num_classes = kClasses;
  return std::make_unique<PointNet2Classifier>(c);
}

void train_steps(benchmark::State& state, pointcloud::PointNetwork& net, int64_t B) {
  const pointcloud::PointBatch batch = sphere_batch(B);
  const Tensor y = labels(B);
  net.train();
  optim::Adam opt(net.parameters(), {});
  auto step = [&] {
    opt.zero_grad();
    const Tensor logits = net.forward(batch);
    Tensor loss = cross_entropy(logits, y);
    if (net.auxiliary_loss().defined()) loss = loss + net.auxiliary_loss();
    loss.backward();
    opt.step();
  };
  step();  // warm-up: allocator caches and Adam state
  bench::NoiseProbe probe;
  for (auto _ : state) step();
  bench::report_common(state, probe);
  state.counters["clouds/s"] = benchmark::Counter(static_cast<double>(B), benchmark::Counter::kIsIterationInvariantRate);
}

void inference(benchmark::State& state, pointcloud::PointNetwork& net, int64_t B) {
  const pointcloud::PointBatch batch = sphere_batch(B);
  net.eval();
  NoGradGuard guard;
  benchmark::DoNotOptimize(net.forward(batch));
  bench::NoiseProbe probe;
  for (auto _ : state) benchmark::DoNotOptimize(net.forward(batch));
  bench::report_common(state, probe);
  state.counters["clouds/s"] = benchmark::Counter(static_cast<double>(B), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_pointnet_cls_train_step(benchmark::State& state) {
  auto net = pointnet(static_cast<int>(state.range(0)));
  train_steps(state, *net, 32);
}
void BM_pointnet_cls_inference(benchmark::State& state) {
  auto net = pointnet(static_cast<int>(state.range(0)));
  inference(state, *net, 32);
}
void BM_pointnet2_ssg_train_step(benchmark::State& state) {
  auto net = pointnet2_ssg();
  train_steps(state, *net, 16);
}
void BM_pointnet2_ssg_inference(benchmark::State& state) {
  auto net = pointnet2_ssg();
  inference(state, *net, 16);
}

}  // namespace

BENCHMARK(BM_pointnet_cls_train_step)->Arg(0)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_pointnet_cls_inference)->Arg(0)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_pointnet2_ssg_train_step)->UseRealTime()->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_pointnet2_ssg_inference)->UseRealTime()->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK_MAIN();
