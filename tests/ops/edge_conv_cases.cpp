// Gradcheck cases: edge_conv_max (train and eval, k = 1, 3, 6, gamma of both
// signs, repeated neighbours in a row = exact ties in the max) and the edge_conv
// composite end to end (weight split into P and Q).
#include "geograd/core/random.h"
#include "geograd/points/edge_conv.h"
#include "ops/op_case.h"

namespace geograd::testing {

namespace {
// (B, N, K) rows in [0, N): the point itself first (as kNN gives), then random
// picks, so rows with K > 2 often repeat a neighbour.
Tensor table(int64_t B, int64_t N, int64_t K) {
  std::vector<int32_t> v(B * N * K);
  for (int64_t e = 0; e < B * N * K; ++e)
    v[e] = e % K == 0 ? static_cast<int32_t>((e / K) % N) : static_cast<int32_t>(global_rng().below(N));
  return ints(v, {B, N, K});
}

GradcheckFn fused(bool training, double slope = 0.2) {
  return [=](const Inputs& in) {
    ops::EdgeConvMax op;
    op.training = training;
    op.slope = slope;
    if (in.size() > 5) op.running_mean = in[5], op.running_var = in[6];
    return record(op, in[0], in[1], in[2], in[3], in[4]);
  };
}
}  // namespace

void add_edge_conv_cases(std::vector<GradCase>& v) {
  const auto inputs = [](int64_t B, int64_t N, int64_t K, int64_t C, bool running) {
    return [=] {
      Inputs in{rand_input({B, N, C}), rand_input({B, N, C}), table(B, N, K), away_from_zero({C}), rand_input({C})};
      if (running) in.push_back(constant({C}, -0.3, 0.3)), in.push_back(constant({C}, 0.5, 1.5));
      return in;
    };
  };
  v.push_back(op_case("edge_conv_max", "edge_conv_max_train_k3", inputs(2, 5, 3, 4, false), fused(true)));
  v.push_back(op_case("edge_conv_max", "edge_conv_max_train_k6_running", inputs(1, 7, 6, 5, true), fused(true)));
  v.push_back(op_case("edge_conv_max", "edge_conv_max_train_k1", inputs(3, 4, 1, 3, false), fused(true, 0.05)));
  v.push_back(op_case("edge_conv_max", "edge_conv_max_eval_k4", inputs(2, 6, 4, 4, true), fused(false)));
  // 70 channels: two channel blocks per sample.
  v.push_back(op_case("edge_conv_max", "edge_conv_max_train_two_blocks", inputs(1, 4, 3, 70, false), fused(true)));
  v.push_back(op_case(
      "edge_conv", "edge_conv_composite",
      [] {
        return Inputs{rand_input({2, 6, 3}), table(2, 6, 4), rand_input({5, 6}), away_from_zero({5}), rand_input({5})};
      },
      [](const Inputs& in) { return points::edge_conv(in[0], in[1], in[2], in[3], in[4], Tensor(), Tensor()); },
      /*composite=*/true));
}

}  // namespace geograd::testing
