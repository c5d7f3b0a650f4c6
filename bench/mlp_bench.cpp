// One MLP training step (bench/mlp_workload.h: batch 256, three hidden layers of
// 1024, cross-entropy, Adam): forward, backward and the optimiser update.
#include "bench_util.h"
#include "mlp_workload.h"

namespace {

void BM_mlp_train_step(benchmark::State& state) {
  geograd::bench::MlpWorkload w;
  for (int i = 0; i < 3; ++i) w.step();  // Adam's state and the allocator cache fill here
  const geograd::bench::NoiseProbe probe;
  for (auto _ : state) benchmark::DoNotOptimize(w.step());
  geograd::bench::report_common(state, probe);
  geograd::bench::set_flop_counter(state, geograd::bench::MlpWorkload::flops_per_step());
}

}  // namespace

BENCHMARK(BM_mlp_train_step)->UseRealTime()->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_MAIN();
