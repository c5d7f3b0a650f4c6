// DiffusionNet's per-mesh precompute (spectral::compute_operators, k = 128) and its
// stages, and the network's training step and inference as the reference driver
// times them (bench_diffusionnet.py: HKS(16) from the eigenbasis, width 128, 4 blocks,
// 8 classes per face, dropout; the step adds NLL, backward and Adam), on the mesh
// file named by GEOGRAD_SPECTRAL_MESH (bench/run_spectral_bench.sh writes the
// reference driver's 5k-vertex mesh there). Threads: GEOGRAD_NUM_THREADS.
#include <cstdlib>

#include "bench_util.h"
#include "geograd/autograd/grad_mode.h"
#include "geograd/core/random.h"
#include "geograd/models/diffusionnet/network.h"
#include "geograd/ops/ops.h"
#include "geograd/optim/adam.h"
#include "geograd/spectral/features.h"
#include "geograd/spectral/heat_kernel.h"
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

// The network, its operators and labels on the (normalised) bench mesh.
struct NetworkWorkload {
  spectral::Operators operators;
  spectral::OperatorTensors tensors;
  Tensor faces, labels;
  std::unique_ptr<models::diffusionnet::DiffusionNet> net;
};

NetworkWorkload* network_workload(benchmark::State& state) {
  static NetworkWorkload* w = nullptr;
  const io::TriangleSoup* mesh = bench_mesh(state);
  if (!mesh || w) return w;
  w = new NetworkWorkload;
  const io::TriangleSoup unit = spectral::unit_radius(*mesh);
  w->operators = spectral::compute_operators(unit, {128});
  w->tensors = spectral::operator_tensors(w->operators, DType::F32);
  w->faces = Tensor::from_vector(unit.faces, Shape{static_cast<int64_t>(unit.faces.size())});
  Rng rng(5);
  std::vector<int32_t> labels(unit.faces.size() / 3);
  for (int32_t& l : labels) l = static_cast<int32_t>(rng.uniform() * 8);
  w->labels = Tensor::from_vector(labels, Shape{static_cast<int64_t>(labels.size())});
  models::diffusionnet::NetworkConfig c;
  c.in_channels = 16, c.out_channels = 8, c.width = 128, c.blocks = 4, c.dropout = true;
  c.readout = models::diffusionnet::Readout::Faces;
  manual_seed(0);
  w->net = std::make_unique<models::diffusionnet::DiffusionNet>(c);
  return w;
}

Tensor hks_input(const NetworkWorkload& w) {
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> hks =
      spectral::heat_kernel_signatures(w.operators.basis, spectral::hks_times(16));
  return Tensor::from_vector(std::vector<double>(hks.data(), hks.data() + hks.size()), Shape{hks.rows(), 16})
      .to(DType::F32);
}

void BM_diffusionnet_train_step(benchmark::State& state) {
  NetworkWorkload* w = network_workload(state);
  if (!w) return;
  optim::Adam adam(w->net->parameters(), {});
  w->net->train();
  const bench::NoiseProbe probe;
  for (auto _ : state) {
    const Tensor logits = w->net->forward(hks_input(*w), w->tensors, w->faces);
    cross_entropy(logits, w->labels).backward();
    adam.step();
    adam.zero_grad();
  }
  bench::report_common(state, probe);
}

void BM_diffusionnet_inference(benchmark::State& state) {
  NetworkWorkload* w = network_workload(state);
  if (!w) return;
  w->net->eval();
  const bench::NoiseProbe probe;
  for (auto _ : state) {
    NoGradGuard no_grad;
    benchmark::DoNotOptimize(w->net->forward(hks_input(*w), w->tensors, w->faces).raw_data());
  }
  bench::report_common(state, probe);
}

}  // namespace

BENCHMARK(BM_operators)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2);
BENCHMARK(BM_laplacian_and_mass)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(0.5);
BENCHMARK(BM_eigenbasis_k128)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2);
BENCHMARK(BM_frames_and_gradient)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(0.5);

BENCHMARK(BM_diffusionnet_train_step)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2);
BENCHMARK(BM_diffusionnet_inference)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1);

BENCHMARK_MAIN();
