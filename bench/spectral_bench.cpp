// DiffusionNet's per-mesh precompute (spectral::compute_operators, k = 128) and its
// stages, on the mesh file named by GEOGRAD_SPECTRAL_MESH (bench/run_spectral_bench.sh
// writes the reference driver's 5k-vertex mesh there). Threads: GEOGRAD_NUM_THREADS.
#include <cstdlib>

#include "bench_util.h"
#include "geograd/spectral/operators.h"

namespace {

using namespace geograd;

const io::TriangleSoup* bench_mesh(benchmark::State& state) {
  static const io::TriangleSoup* mesh = [] {
    const char* path = std::getenv("GEOGRAD_SPECTRAL_MESH");
    return path ? new io::TriangleSoup(io::read_mesh(path)) : nullptr;
  }();
  if (!mesh) state.SkipWithError("set GEOGRAD_SPECTRAL_MESH to a mesh file");
  return mesh;
}

void report(benchmark::State& state, const io::TriangleSoup& mesh, const bench::NoiseProbe& probe) {
  bench::report_common(state, probe);
  state.counters["vertices"] = static_cast<double>(mesh.num_vertices());
}

void BM_operators(benchmark::State& state) {
  const io::TriangleSoup* mesh = bench_mesh(state);
  if (!mesh) return;
  const bench::NoiseProbe probe;
  for (auto _ : state) benchmark::DoNotOptimize(spectral::compute_operators(*mesh, {128}).basis.values.data());
  report(state, *mesh, probe);
}

void BM_laplacian_and_mass(benchmark::State& state) {
  const io::TriangleSoup* mesh = bench_mesh(state);
  if (!mesh) return;
  const bench::NoiseProbe probe;
  for (auto _ : state) {
    benchmark::DoNotOptimize(spectral::cotan_laplacian(*mesh).nonZeros());
    benchmark::DoNotOptimize(spectral::vertex_areas(*mesh).data());
  }
  report(state, *mesh, probe);
}

void BM_eigenbasis_k128(benchmark::State& state) {
  const io::TriangleSoup* mesh = bench_mesh(state);
  if (!mesh) return;
  const spectral::SparseMatrix l = spectral::cotan_laplacian(*mesh);
  Eigen::VectorXd mass = spectral::vertex_areas(*mesh);
  mass.array() += 1e-8 * mass.mean();
  const bench::NoiseProbe probe;
  for (auto _ : state) benchmark::DoNotOptimize(spectral::smallest_eigenpairs(l, mass, 128, mesh->source).values.data());
  report(state, *mesh, probe);
}

void BM_frames_and_gradient(benchmark::State& state) {
  const io::TriangleSoup* mesh = bench_mesh(state);
  if (!mesh) return;
  const bench::NoiseProbe probe;
  for (auto _ : state)
    benchmark::DoNotOptimize(spectral::gradient_operators(*mesh, spectral::tangent_frames(*mesh)).x.nonZeros());
  report(state, *mesh, probe);
}

}  // namespace

BENCHMARK(BM_operators)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2);
BENCHMARK(BM_laplacian_and_mass)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(0.5);
BENCHMARK(BM_eigenbasis_k128)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2);
BENCHMARK(BM_frames_and_gradient)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(0.5);

BENCHMARK_MAIN();
