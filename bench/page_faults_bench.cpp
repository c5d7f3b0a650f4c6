// Minor page faults per training step (getrusage ru_minflt) of the MLP step of
// bench/mlp_workload.h, from the very first step on. With the caching allocator
// under every tensor, a step in steady state takes no fresh pages from the kernel
// (measured: the second step still maps ~1.5k pages, later ones at most 1).
// Prints the count of every step to stderr; the counters give the first step, the
// second, and the largest count from the third step on.
#include <algorithm>
#include <cstdio>
#include <vector>

#include "bench_util.h"
#include "mlp_workload.h"

namespace {

void BM_mlp_step_minor_faults(benchmark::State& state) {
  geograd::bench::MlpWorkload w;
  std::vector<int64_t> faults;
  const geograd::bench::NoiseProbe probe;
  for (auto _ : state) {
    const int64_t before = geograd::bench::minor_faults();
    benchmark::DoNotOptimize(w.step());
    faults.push_back(geograd::bench::minor_faults() - before);
  }
  std::fprintf(stderr, "minor faults per step:");
  for (int64_t f : faults) std::fprintf(stderr, " %lld", static_cast<long long>(f));
  std::fprintf(stderr, "\n");
  state.counters["faults_step1"] = static_cast<double>(faults.at(0));
  state.counters["faults_step2"] = static_cast<double>(faults.at(1));
  state.counters["faults_max_step3+"] = static_cast<double>(*std::max_element(faults.begin() + 2, faults.end()));
  geograd::bench::report_common(state, probe);
}

}  // namespace

BENCHMARK(BM_mlp_step_minor_faults)->Iterations(20)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
