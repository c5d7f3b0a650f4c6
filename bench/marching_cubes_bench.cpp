// Marching cubes over a dense grid of a sphere's signed distance (the size DeepSDF
// extracts at: 256^3) and of a noisy field whose every cube is active.
#include <benchmark/benchmark.h>

#include <cmath>

#include "geograd/core/random.h"
#include "geograd/recon/marching_cubes.h"

namespace {

geograd::recon::ScalarGrid sphere_grid(int64_t n) {
  geograd::recon::ScalarGrid g;
  g.size = {n, n, n};
  g.origin = {-1, -1, -1};
  const double h = 2.0 / double(n - 1);
  g.spacing = {h, h, h};
  g.values.resize(n * n * n);
  for (int64_t z = 0; z < n; ++z)
    for (int64_t y = 0; y < n; ++y)
      for (int64_t x = 0; x < n; ++x) {
        const double p[3] = {-1 + h * x, -1 + h * y, -1 + h * z};
        g.values[x + n * (y + n * z)] = static_cast<float>(std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) - 0.7);
      }
  return g;
}

void run(benchmark::State& state, const geograd::recon::ScalarGrid& g) {
  int64_t faces = 0;
  for (auto _ : state) {
    const geograd::recon::IsoSurface m = geograd::recon::marching_cubes(g, 0);
    faces = m.num_faces();
    benchmark::DoNotOptimize(m.faces.data());
  }
  state.counters["faces"] = static_cast<double>(faces);
}

void BM_MarchingCubesSphere(benchmark::State& state) { run(state, sphere_grid(state.range(0))); }
BENCHMARK(BM_MarchingCubesSphere)->Arg(128)->Arg(256)->Unit(benchmark::kMillisecond)->UseRealTime();

// Uniform noise: nearly every cube active, many of them ambiguous.
void BM_MarchingCubesNoise(benchmark::State& state) {
  geograd::recon::ScalarGrid g = sphere_grid(state.range(0));
  geograd::Rng rng(1);
  for (float& v : g.values) v = static_cast<float>(rng.uniform(-1, 1));
  run(state, g);
}
BENCHMARK(BM_MarchingCubesNoise)->Arg(64)->Arg(128)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
