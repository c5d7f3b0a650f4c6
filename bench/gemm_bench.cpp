// sgemm C = A * B (and C = A * B^T, the layout Linear uses) on square float32
// matrices through kernels::gemm: serial Eigen GEMMs on slabs of C, one per thread.
// Threads: GEOGRAD_NUM_THREADS (bench/run_core_bench.sh sets 2). The output's
// context records Eigen's instruction sets (AVX512 expected with -march=native).
#include <Eigen/Core>

#include "bench_util.h"
#include "geograd/tensor/kernels.h"

namespace {

void run_gemm(benchmark::State& state, bool trans_b) {
  const int64_t n = state.range(0);
  const geograd::Tensor a = geograd::Tensor::uniform({n, n}, -1, 1);
  const geograd::Tensor b = geograd::Tensor::uniform({n, n}, -1, 1);
  geograd::Tensor c = geograd::Tensor::empty({n, n});
  const float *pa = a.data<float>(), *pb = b.data<float>();
  float* pc = c.data<float>();
  const geograd::bench::NoiseProbe probe;
  for (auto _ : state) {
    geograd::kernels::gemm<float>(false, trans_b, n, n, n, 1.f, pa, n, pb, n, 0.f, pc, n);
    benchmark::DoNotOptimize(pc);
    benchmark::ClobberMemory();
  }
  geograd::bench::report_common(state, probe);
  geograd::bench::set_flop_counter(state, 2.0 * n * n * n);
}

void BM_sgemm_nn(benchmark::State& state) { run_gemm(state, false); }
void BM_sgemm_nt(benchmark::State& state) { run_gemm(state, true); }

}  // namespace

BENCHMARK(BM_sgemm_nn)->Arg(64)->Arg(256)->Arg(1024)->UseRealTime()->MinTime(0.5);
BENCHMARK(BM_sgemm_nt)->Arg(1024)->UseRealTime()->MinTime(0.5);

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::AddCustomContext("eigen_simd", Eigen::SimdInstructionSetsInUse());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
