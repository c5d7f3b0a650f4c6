// Gradcheck cases: the fused_norm op and the four normalisation layers built on it.
#include "geograd/ops/normalize.h"
#include "ops/op_case.h"

namespace geograd::testing {

void add_norm_cases(std::vector<GradCase>& v) {
  v.push_back(op_case("fused_norm", "standardize_PACB",
                      [] { return Inputs{rand_input({2, 3, 4})}; },
                      [](const Inputs& in) { return standardize(in[0], {2, 3, 2, 2}, 1e-5); }));
  v.push_back(op_case("fused_norm", "standardize_rows",
                      [] { return Inputs{rand_input({4, 5})}; },
                      [](const Inputs& in) { return standardize(in[0], {1, 1, 4, 5}, 0.1); }));
  // Everything fused: affine over the row (4 values repeated over a row of 8),
  // residual, ReLU; kinks are a measure-zero event for random inputs.
  v.push_back(op_case("fused_norm", "fused_norm_affine_residual_relu",
                      [] {
                        return Inputs{rand_input({2, 3, 8}), rand_input({4}), rand_input({4}), rand_input({2, 3, 8})};
                      },
                      [](const Inputs& in) {
                        return fused_norm(in[0], {2, 3, 2, 4}, in[1], in[2], 1e-5, NormFusion{in[3], true});
                      }));
  // One row per statistic group (A == 1, walked as P * C rows), weight over the whole row.
  v.push_back(op_case("fused_norm", "fused_norm_flat_rows_weight_only",
                      [] { return Inputs{rand_input({2, 3, 4}), rand_input({12})}; },
                      [](const Inputs& in) { return fused_norm(in[0], {2, 1, 3, 4}, in[1], Tensor(), 1e-5); }));
  v.push_back(op_case("fused_norm", "fused_norm_relu_input_affine_relu",
                      [] { return Inputs{rand_input({2, 4, 3}), rand_input({3}), rand_input({3})}; },
                      [](const Inputs& in) {
                        return fused_norm(in[0], {2, 4, 3, 1}, in[1], in[2], 1e-5, NormFusion{Tensor(), true, true});
                      }));
  v.push_back(op_case("fused_norm", "fused_norm_bias_residual_no_relu",
                      [] { return Inputs{rand_input({5, 3}), rand_input({3}), rand_input({5, 3})}; },
                      [](const Inputs& in) {
                        return fused_norm(in[0], {1, 5, 3, 1}, Tensor(), in[1], 1e-5, NormFusion{in[2], false});
                      }));
  // Running stats are updated on every evaluation; in training they do not
  // affect the output.
  v.push_back(op_case("batch_norm", "batch_norm_train_2d",
                      [] {
                        return Inputs{rand_input({6, 3}), constant({3}), constant({3}, 0.5, 2.0), rand_input({3}),
                                      rand_input({3})};
                      },
                      [](const Inputs& in) { return batch_norm(in[0], in[1], in[2], in[3], in[4], true); }, true));
  v.push_back(op_case("batch_norm", "batch_norm_train_3d_plain", [] { return Inputs{rand_input({2, 4, 3})}; },
                      [](const Inputs& in) { return batch_norm(in[0], Tensor(), Tensor(), Tensor(), Tensor(), true); },
                      true));
  v.push_back(op_case("batch_norm", "batch_norm_eval",
                      [] {
                        return Inputs{rand_input({2, 4, 3}), constant({3}), constant({3}, 0.5, 2.0), rand_input({3}),
                                      rand_input({3})};
                      },
                      [](const Inputs& in) { return batch_norm(in[0], in[1], in[2], in[3], in[4], false); }, true));
  v.push_back(op_case("group_norm", "group_norm",
                      [] { return Inputs{rand_input({2, 3, 4}), rand_input({4}), rand_input({4})}; },
                      [](const Inputs& in) { return group_norm(in[0], 2, in[1], in[2]); }, true));
  v.push_back(op_case("instance_norm", "instance_norm_no_affine", [] { return Inputs{rand_input({2, 4, 3})}; },
                      [](const Inputs& in) { return instance_norm(in[0]); }, true));
  v.push_back(op_case("instance_norm", "instance_norm_residual_relu",
                      [] { return Inputs{rand_input({2, 4, 3}), rand_input({2, 4, 3})}; },
                      [](const Inputs& in) {
                        return instance_norm(in[0], Tensor(), Tensor(), 1e-5, NormFusion{in[1], true});
                      }, true));
  v.push_back(op_case("group_norm", "group_norm_relu",
                      [] { return Inputs{rand_input({2, 3, 4}), rand_input({4}), rand_input({4})}; },
                      [](const Inputs& in) { return group_norm(in[0], 2, in[1], in[2], 1e-5, NormFusion{Tensor(), true}); },
                      true));
  v.push_back(op_case("batch_norm", "batch_norm_train_relu_input",
                      [] {
                        return Inputs{rand_input({2, 4, 3}), constant({3}), constant({3}, 0.5, 2.0), rand_input({3}),
                                      rand_input({3})};
                      },
                      [](const Inputs& in) {
                        return batch_norm(in[0], in[1], in[2], in[3], in[4], true, 0.1, 1e-5, NormFusion{Tensor(), false, true});
                      }, true));
  v.push_back(op_case("batch_norm", "batch_norm_eval_residual_relu",
                      [] {
                        return Inputs{rand_input({2, 4, 3}), constant({3}), constant({3}, 0.5, 2.0), rand_input({3}),
                                      rand_input({3}), rand_input({2, 4, 3})};
                      },
                      [](const Inputs& in) {
                        return batch_norm(in[0], in[1], in[2], in[3], in[4], false, 0.1, 1e-5, NormFusion{in[5], true});
                      }, true));
  v.push_back(op_case("layer_norm", "layer_norm",
                      [] { return Inputs{rand_input({2, 3, 5}), rand_input({5}), rand_input({5})}; },
                      [](const Inputs& in) { return layer_norm(in[0], in[1], in[2]); }, true));
}

}  // namespace geograd::testing
