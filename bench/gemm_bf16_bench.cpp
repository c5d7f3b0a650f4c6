// bf16 (AMX) against fp32 (Eigen) GEMM through kernels::gemm<float>, on 1024^3 and
// the shapes our models run, in the transposes their forward and backward passes
// use, at 1 and 2 threads (slabs of C, one serial kernel per thread). Each name is
// <shape>/<op(A)op(B)>/<precision>/threads:<t>; GFLOP/s counts 2 m n k.
//   MeshConv: 16 meshes x 750 edges = 12000 rows, k = 5 C_in, n = C_out
//   MLP (bench/mlp_bench.cpp): batch 256, 1024 x 1024 layers
//   DGCNN: per-point products of 16 x 1024 points, C -> C' (and the 512 -> 1024 conv)
#include <string>
#include <vector>

#include "bench_util.h"
#include "geograd/tensor/gemm_bf16.h"
#include "geograd/tensor/kernels.h"

namespace {

struct Shape {
  std::string name;
  int64_t m, n, k;
  bool ta, tb;
};

// Forward y = x W^T (nt), backward dx = g W (nn) and dW = g^T x (tn) of a layer
// with `rows` inputs of width c_in and outputs of width c_out.
void add_layer(std::vector<Shape>& out, const std::string& name, int64_t rows, int64_t c_in, int64_t c_out) {
  out.push_back({name + "_fwd", rows, c_out, c_in, false, true});
  out.push_back({name + "_dx", rows, c_in, c_out, false, false});
  out.push_back({name + "_dW", c_out, c_in, rows, true, false});
}

std::vector<Shape> shapes() {
  std::vector<Shape> s = {{"square1024", 1024, 1024, 1024, false, false},
                          {"square1024", 1024, 1024, 1024, false, true},
                          {"square1024", 1024, 1024, 1024, true, false},
                          {"square1024", 1024, 1024, 1024, true, true}};
  for (int64_t c : {64, 128, 256}) add_layer(s, "meshconv_C" + std::to_string(c), 12000, 5 * c, c);
  add_layer(s, "mlp1024", 256, 1024, 1024);
  add_layer(s, "dgcnn_64to64", 16384, 64, 64);
  add_layer(s, "dgcnn_128to256", 16384, 128, 256);
  add_layer(s, "dgcnn_512to1024", 16384, 512, 1024);
  return s;
}

void run(benchmark::State& state, Shape sh, geograd::MatmulPrecision precision, int threads) {
  geograd::set_num_threads(threads);
  geograd::set_matmul_precision(precision);
  const geograd::Tensor a = geograd::Tensor::uniform({sh.m * sh.k}, -1, 1);
  const geograd::Tensor b = geograd::Tensor::uniform({sh.k * sh.n}, -1, 1);
  geograd::Tensor c = geograd::Tensor::empty({sh.m * sh.n});
  const int64_t lda = sh.ta ? sh.m : sh.k, ldb = sh.tb ? sh.k : sh.n;
  const float *pa = a.data<float>(), *pb = b.data<float>();
  float* pc = c.data<float>();
  geograd::kernels::gemm<float>(sh.ta, sh.tb, sh.m, sh.n, sh.k, 1.f, pa, lda, pb, ldb, 0.f, pc, sh.n);  // warm-up
  const geograd::bench::NoiseProbe probe;
  for (auto _ : state) {
    geograd::kernels::gemm<float>(sh.ta, sh.tb, sh.m, sh.n, sh.k, 1.f, pa, lda, pb, ldb, 0.f, pc, sh.n);
    benchmark::DoNotOptimize(pc);
    benchmark::ClobberMemory();
  }
  geograd::bench::report_common(state, probe);
  geograd::bench::set_flop_counter(state, 2.0 * sh.m * sh.n * sh.k);
  geograd::set_matmul_precision(geograd::MatmulPrecision::fp32);
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  const bool amx = geograd::bf16_gemm_available();
  benchmark::AddCustomContext("bf16_gemm_available", amx ? "yes" : "no");
  for (const Shape& sh : shapes()) {
    const std::string ops = std::string(sh.ta ? "t" : "n") + (sh.tb ? "t" : "n");
    for (int threads : {1, 2}) {
      for (auto p : {geograd::MatmulPrecision::fp32, geograd::MatmulPrecision::bf16}) {
        if (p == geograd::MatmulPrecision::bf16 && !amx) continue;
        const std::string name = sh.name + "/" + ops + (p == geograd::MatmulPrecision::bf16 ? "/bf16" : "/fp32") +
                                 "/threads:" + std::to_string(threads);
        benchmark::RegisterBenchmark(name.c_str(), run, sh, p, threads)
            ->UseRealTime()
            ->Unit(benchmark::kMillisecond)
            ->MinTime(0.3);
      }
    }
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
