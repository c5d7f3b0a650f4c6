// One MLP training step (bench/mlp_workload.h: batch 256, three hidden layers of
// 1024, cross-entropy, Adam): forward, backward and the optimiser update; and the
// Adam update alone on the same 2.4M parameters (the step's share that is pure
// memory traffic); and the step's GEMM shapes through kernels::gemm (which side
// of C the threads split matters for these).
#include "bench_util.h"
#include "mlp_workload.h"
#include "geograd/tensor/kernels.h"

namespace {

void BM_mlp_train_step(benchmark::State& state) {
  geograd::bench::MlpWorkload w;
  for (int i = 0; i < 3; ++i) w.step();  // Adam's state and the allocator cache fill here
  const geograd::bench::NoiseProbe probe;
  for (auto _ : state) benchmark::DoNotOptimize(w.step());
  geograd::bench::report_common(state, probe);
  geograd::bench::set_flop_counter(state, geograd::bench::MlpWorkload::flops_per_step());
}

void BM_mlp_adam_update(benchmark::State& state) {
  geograd::bench::MlpWorkload w;
  for (int i = 0; i < 3; ++i) w.step();  // gradients stay in place for the timed updates
  const geograd::bench::NoiseProbe probe;
  for (auto _ : state) w.adam->step();
  geograd::bench::report_common(state, probe);
}

// C (m x n) = A (m x k) * B^T, B stored (n x k): the forward's and dX's shape.
void BM_mlp_gemm(benchmark::State& state) {
  const int64_t m = state.range(0), n = state.range(1), k = state.range(2);
  const geograd::Tensor a = geograd::Tensor::normal({m, k}, 0, 1), b = geograd::Tensor::normal({n, k}, 0, 1);
  geograd::Tensor c = geograd::Tensor::empty({m, n});
  const geograd::bench::NoiseProbe probe;
  for (auto _ : state)
    geograd::kernels::gemm<float>(false, true, m, n, k, 1.0f, a.data<float>(), k, b.data<float>(), k, 0.0f,
                                  c.data<float>(), n);
  geograd::bench::report_common(state, probe);
  geograd::bench::set_flop_counter(state, 2.0 * m * n * k);
}

}  // namespace

BENCHMARK(BM_mlp_gemm)->Args({256, 1024, 1024})->Args({1024, 1024, 256})->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_mlp_adam_update)->UseRealTime()->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_mlp_train_step)->UseRealTime()->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_MAIN();
