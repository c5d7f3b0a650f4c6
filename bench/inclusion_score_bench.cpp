// The soft regular triangulation (recon/inclusion_score.h) at the method's sizes
// (K = 80 neighbours, T = 2800 candidates, float32) on a jittered grid of N points:
//   BM_inclusion_candidates/N   the choice of neighbours and pairs (no gradient)
//   BM_inclusion_score/N        score forward + backward of sum(score), as one
//                               optimisation step needs it
// Counters: peak_rss_mb (the process's peak resident set so far: run one N per
// process for a clean number, as bench/run_recon_bench.sh does). Its PyTorch peer,
// bench/peer/bench_inclusion_score.py, builds the same points with the same formula
// and computes the same scores densely, as the authors' code does.
#include <sys/resource.h>

#include <cmath>

#include "bench_util.h"
#include "geograd/ops/ops.h"
#include "geograd/recon/inclusion_score.h"

namespace {

using namespace geograd;

// Point i of N on a jittered sqrt(N) x sqrt(N) grid of the unit square, and its
// weight: a formula the Python peer repeats exactly.
void jittered_grid(int64_t n, Tensor& points, Tensor& weights) {
  const int64_t side = static_cast<int64_t>(std::ceil(std::sqrt(static_cast<double>(n))));
  std::vector<float> p(2 * n), w(n);
  for (int64_t i = 0; i < n; ++i) {
    p[2 * i] = static_cast<float>((i % side + 0.5 + 0.3 * std::sin(12.9898 * i)) / side);
    p[2 * i + 1] = static_cast<float>((i / side + 0.5 + 0.3 * std::sin(78.233 * i)) / side);
    w[i] = static_cast<float>(0.02 * (1 + std::sin(3.7 * i)) / (side * side));
  }
  points = Tensor::from_vector(p, Shape{n, 2});
  weights = Tensor::from_vector(w, Shape{n});
}

double peak_rss_mb() {
  rusage r{};
  getrusage(RUSAGE_SELF, &r);
  return r.ru_maxrss / 1024.0;
}

void BM_inclusion_candidates(benchmark::State& state) {
  Tensor p, w;
  jittered_grid(state.range(0), p, w);
  const bench::NoiseProbe probe;
  for (auto _ : state) {
    const recon::InclusionCandidates c = recon::inclusion_candidates(p, w);
    benchmark::DoNotOptimize(c.pairs.raw_data());
  }
  bench::report_common(state, probe);
  state.counters["peak_rss_mb"] = peak_rss_mb();
}

void BM_inclusion_score(benchmark::State& state) {
  Tensor p, w;
  jittered_grid(state.range(0), p, w);
  const recon::InclusionCandidates c = recon::inclusion_candidates(p, w);
  p.set_requires_grad(), w.set_requires_grad();
  const bench::NoiseProbe probe;
  for (auto _ : state) {
    p.zero_grad(), w.zero_grad();
    sum(recon::inclusion_score(p, w, c)).backward();
    benchmark::DoNotOptimize(p.grad().raw_data());
  }
  bench::report_common(state, probe);
  state.counters["peak_rss_mb"] = peak_rss_mb();
}

}  // namespace

BENCHMARK(BM_inclusion_candidates)->Arg(1000)->Arg(10000)->ArgNames({"N"})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_inclusion_score)->Arg(1000)->Arg(10000)->ArgNames({"N"})->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
