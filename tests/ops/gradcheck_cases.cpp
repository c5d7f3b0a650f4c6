#include "ops/gradcheck_cases.h"

#include "geograd/core/random.h"

namespace geograd::testing {

Tensor rand_input(const Shape& s, double lo, double hi) {
  Tensor t = Tensor::uniform(s, lo, hi, DType::F64);
  t.set_requires_grad();
  return t;
}

Tensor away_from_zero(const Shape& s) {
  Tensor t = Tensor::uniform(s, 0.2, 1.0, DType::F64);
  double* p = t.data<double>();
  for (int64_t i = 0; i < t.numel(); ++i)
    if (global_rng().uniform() < 0.5) p[i] = -p[i];
  t.set_requires_grad();
  return t;
}

const std::vector<GradCase>& op_cases() {
  static const std::vector<GradCase> cases = [] {
    std::vector<GradCase> v;
    add_elementwise_cases(v);
    add_linalg_shape_reduce_cases(v);
    add_index_cases(v);
    add_neighbor_cases(v);
    add_norm_cases(v);
    add_loss_cases(v);
    add_mesh_cases(v);
    add_edge_conv_cases(v);
    add_points_cases(v);
    add_fused_linear_norm_cases(v);
    add_recon_cases(v);
    add_lift_cases(v);
    add_spectral_cases(v);
    add_graph_cases(v);
    return v;
  }();
  return cases;
}

}  // namespace geograd::testing
