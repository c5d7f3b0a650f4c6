// The fused neighbour op gather_linear(x, nbr, W, b) against the two-op version
// linear(reshape(index_select(x, 0, nbr.flat), M, K*C), W, b), forward alone and
// forward + backward (gradients for x, W and b), on two shapes:
//   mesh: N = M = 12000 rows (16 meshes of 750 edges), K = 5, C = Cout = 64
//   knn:  N = M = 16384 rows (16 clouds of 1024 points), K = 20, C = Cout = 64
// Indices are uniform random rows. bench/peer/bench_core.py times PyTorch's
// index_select + linear on the same shapes.
#include "bench_util.h"
#include "geograd/core/random.h"
#include "geograd/ops/index.h"
#include "geograd/ops/linalg.h"
#include "geograd/ops/neighbor_linear.h"
#include "geograd/ops/shape.h"

namespace {

using geograd::Tensor;

struct Problem {
  Tensor x, nbr, flat_nbr, w, b, seed;
  int64_t m, k, c;
};

Problem make_problem(int64_t n, int64_t k, int64_t c, int64_t cout) {
  geograd::manual_seed(1);
  geograd::Rng rng(2);
  std::vector<int32_t> idx(static_cast<size_t>(n * k));
  for (auto& i : idx) i = static_cast<int32_t>(rng.below(static_cast<uint64_t>(n)));
  Problem p;
  p.m = n, p.k = k, p.c = c;
  p.x = Tensor::normal({n, c}, 0, 1);
  p.nbr = Tensor::from_vector(idx, {n, k});
  p.flat_nbr = p.nbr.view_as_shape({n * k});
  p.w = Tensor::normal({cout, k * c}, 0, 0.05);
  p.b = Tensor::normal({cout}, 0, 0.05);
  p.seed = Tensor::normal({n, cout}, 0, 1);
  return p;
}

Tensor fused(const Problem& p) { return geograd::gather_linear(p.x, p.nbr, p.w, p.b); }
Tensor two_op(const Problem& p) {
  return geograd::linear(geograd::reshape(geograd::index_select(p.x, 0, p.flat_nbr), {p.m, p.k * p.c}), p.w, p.b);
}

template <class Op>
void run(benchmark::State& state, Op op, bool with_backward) {
  Problem p = state.range(0) == 0 ? make_problem(12000, 5, 64, 64) : make_problem(16384, 20, 64, 64);
  state.SetLabel(state.range(0) == 0 ? "mesh N=12000 K=5 C=64" : "knn N=16384 K=20 C=64");
  if (with_backward)
    for (Tensor* t : {&p.x, &p.w, &p.b}) t->set_requires_grad();
  const geograd::bench::NoiseProbe probe;
  for (auto _ : state) {
    if (with_backward) {
      for (Tensor* t : {&p.x, &p.w, &p.b}) t->zero_grad();
      op(p).backward(p.seed);
    } else {
      geograd::NoGradGuard no_grad;
      benchmark::DoNotOptimize(op(p).raw_data());
    }
  }
  geograd::bench::report_common(state, probe);
}

void BM_gather_linear_fused_fwd(benchmark::State& s) { run(s, fused, false); }
void BM_gather_linear_two_op_fwd(benchmark::State& s) { run(s, two_op, false); }
void BM_gather_linear_fused_fwd_bwd(benchmark::State& s) { run(s, fused, true); }
void BM_gather_linear_two_op_fwd_bwd(benchmark::State& s) { run(s, two_op, true); }

}  // namespace

BENCHMARK(BM_gather_linear_fused_fwd)->Arg(0)->Arg(1)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_gather_linear_two_op_fwd)->Arg(0)->Arg(1)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_gather_linear_fused_fwd_bwd)->Arg(0)->Arg(1)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_gather_linear_two_op_fwd_bwd)->Arg(0)->Arg(1)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
