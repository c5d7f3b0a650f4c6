// Gradcheck cases: gather_linear (with -1 entries and repeated neighbours).
#include "geograd/core/random.h"
#include "geograd/ops/neighbor_linear.h"
#include "ops/op_case.h"

namespace geograd::testing {

namespace {
// (M, K) rows of x in [-1, N): about one entry in five is -1.
Tensor neighbours(int64_t M, int64_t K, int64_t N) {
  std::vector<int32_t> v(M * K);
  for (auto& i : v) i = static_cast<int32_t>(global_rng().below(N + N / 4 + 1)) - static_cast<int32_t>(N / 4 + 1);
  for (auto& i : v) i = i < -1 ? -1 : i;
  return ints(v, {M, K});
}
}  // namespace

void add_neighbor_cases(std::vector<GradCase>& v) {
  v.push_back(op_case("gather_linear", "gather_linear_bias",
                      [] { return Inputs{rand_input({6, 3}), neighbours(5, 4, 6), rand_input({2, 12}), rand_input({2})}; },
                      [](const Inputs& in) { return gather_linear(in[0], in[1], in[2], in[3]); }));
  // Several row blocks are covered by neighbor_linear_test.cpp (against the unfused ops).
  v.push_back(op_case("gather_linear", "gather_linear_nobias",
                      [] { return Inputs{rand_input({9, 2}), neighbours(70, 3, 9), rand_input({3, 6})}; },
                      [](const Inputs& in) { return gather_linear(in[0], in[1], in[2]); }));
}

}  // namespace geograd::testing
