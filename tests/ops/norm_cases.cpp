// Gradcheck cases: standardize and the four normalisation layers built on it.
#include "geograd/ops/normalize.h"
#include "ops/op_case.h"

namespace geograd::testing {

void add_norm_cases(std::vector<GradCase>& v) {
  v.push_back(op_case("standardize", "standardize_PACB",
                      [] { return Inputs{rand_input({2, 3, 4})}; },
                      [](const Inputs& in) { return standardize(in[0], {2, 3, 2, 2}, 1e-5); }));
  v.push_back(op_case("standardize", "standardize_rows",
                      [] { return Inputs{rand_input({4, 5})}; },
                      [](const Inputs& in) { return standardize(in[0], {1, 1, 4, 5}, 0.1); }));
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
  v.push_back(op_case("layer_norm", "layer_norm",
                      [] { return Inputs{rand_input({2, 3, 5}), rand_input({5}), rand_input({5})}; },
                      [](const Inputs& in) { return layer_norm(in[0], in[1], in[2]); }, true));
}

}  // namespace geograd::testing
