// sgemm C = A * B (and C = A * B^T, the layout Linear uses) on square float32
// matrices through kernels::gemm, i.e. Eigen's GEMM with geograd's thread count.
// Threads: GEOGRAD_NUM_THREADS (bench/run_core_bench.sh sets 2).
// BM_sgemm_nn_rowsplit is an experiment for docs/results.md: the rows of C split
// into one slab per thread by parallel_for, each slab a serial Eigen GEMM
// (Eigen does not nest threads inside an OpenMP region), instead of Eigen's own
// OpenMP split.
#include "bench_util.h"
#include "geograd/tensor/kernels.h"

namespace {

enum class Mode { kNN, kNT, kNNRowSplit };

void run_gemm(benchmark::State& state, Mode mode) {
  const bool trans_b = mode == Mode::kNT;
  const int64_t n = state.range(0);
  const geograd::Tensor a = geograd::Tensor::uniform({n, n}, -1, 1);
  const geograd::Tensor b = geograd::Tensor::uniform({n, n}, -1, 1);
  geograd::Tensor c = geograd::Tensor::empty({n, n});
  const geograd::bench::NoiseProbe probe;
  const float *pa = a.data<float>(), *pb = b.data<float>();
  float* pc = c.data<float>();
  for (auto _ : state) {
    if (mode == Mode::kNNRowSplit) {
      geograd::parallel_for(n, 16, [&](int64_t r0, int64_t r1) {
        geograd::kernels::gemm<float>(false, false, r1 - r0, n, n, 1.f, pa + r0 * n, n, pb, n, 0.f, pc + r0 * n, n);
      });
    } else {
      geograd::kernels::gemm<float>(false, trans_b, n, n, n, 1.f, pa, n, pb, n, 0.f, pc, n);
    }
    benchmark::DoNotOptimize(c.data<float>());
    benchmark::ClobberMemory();
  }
  geograd::bench::report_common(state, probe);
  geograd::bench::set_flop_counter(state, 2.0 * n * n * n);
}

void BM_sgemm_nn(benchmark::State& state) { run_gemm(state, Mode::kNN); }
void BM_sgemm_nt(benchmark::State& state) { run_gemm(state, Mode::kNT); }
void BM_sgemm_nn_rowsplit(benchmark::State& state) { run_gemm(state, Mode::kNNRowSplit); }

}  // namespace

BENCHMARK(BM_sgemm_nn)->Arg(64)->Arg(256)->Arg(1024)->UseRealTime()->MinTime(0.5);
BENCHMARK(BM_sgemm_nt)->Arg(1024)->UseRealTime()->MinTime(0.5);
BENCHMARK(BM_sgemm_nn_rowsplit)->Arg(64)->Arg(256)->Arg(1024)->UseRealTime()->MinTime(0.5);
BENCHMARK_MAIN();
