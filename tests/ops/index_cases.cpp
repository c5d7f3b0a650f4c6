// Gradcheck cases: index_select, gather, scatter_*, where, masked_fill, dropout.
#include "geograd/core/random.h"
#include "geograd/ops/ops.h"
#include "ops/op_case.h"

namespace geograd::testing {

namespace {
// Segment ids for 7 rows into 6 segments; segments 3 and 5 stay empty.
Tensor segments() { return ints({0, 2, 2, 4, 0, 2, 1}, {7}); }

// (7, 3) with all values distinct, so every segment max is unique.
Tensor distinct_rows() {
  Tensor t = Tensor::empty({7, 3}, DType::F64);
  const std::vector<int> p = global_rng().permutation(21);
  for (int i = 0; i < 21; ++i) t.data<double>()[i] = 0.1 * p[i] - 1.0;
  t.set_requires_grad();
  return t;
}
}  // namespace

void add_index_cases(std::vector<GradCase>& v) {
  v.push_back(op_case("index_select", "index_select_dim0_repeats",
                      [] { return Inputs{rand_input({5, 3}), ints({4, 0, 4, 2}, {4})}; },
                      [](const Inputs& in) { return index_select(in[0], 0, in[1]); }));
  v.push_back(op_case("index_select", "index_select_dim1",
                      [] { return Inputs{rand_input({2, 5, 3}), ints({1, 1, 3}, {3})}; },
                      [](const Inputs& in) { return index_select(in[0], -2, in[1]); }));
  v.push_back(op_case("gather", "gather_dim1_smaller_index",
                      [] {
                        std::vector<int32_t> idx(16);
                        for (auto& i : idx) i = static_cast<int32_t>(global_rng().below(5));
                        return Inputs{rand_input({3, 5, 2}), ints(idx, {2, 4, 2})};
                      },
                      [](const Inputs& in) { return gather(in[0], 1, in[1]); }));
  v.push_back(op_case("gather", "gather_dim0",
                      [] { return Inputs{rand_input({3, 4}), ints({2, 0, 0, 1, 1, 1, 2, 0}, {2, 4})}; },
                      [](const Inputs& in) { return gather(in[0], 0, in[1]); }));
  v.push_back(op_case("scatter_add", "scatter_add_empty_segments",
                      [] { return Inputs{rand_input({7, 3}), segments()}; },
                      [](const Inputs& in) { return scatter_add(in[0], in[1], 6); }));
  v.push_back(op_case("scatter_add", "scatter_add_3d",
                      [] { return Inputs{rand_input({7, 2, 2}), segments()}; },
                      [](const Inputs& in) { return scatter_add(in[0], in[1], 5); }));
  v.push_back(op_case("scatter_max", "scatter_max_empty_segments",
                      [] { return Inputs{distinct_rows(), segments()}; },
                      [](const Inputs& in) { return scatter_max(in[0], in[1], 6); }));
  v.push_back(op_case("scatter_mean", "scatter_mean", [] { return Inputs{rand_input({7, 3}), segments()}; },
                      [](const Inputs& in) { return scatter_mean(in[0], in[1], 6); }, true));

  v.push_back(op_case("where", "where_int_mask_broadcast",
                      [] {
                        std::vector<int32_t> m(12);
                        for (auto& x : m) x = static_cast<int32_t>(global_rng().below(3));  // 0, 1, 2
                        return Inputs{ints(m, {3, 4}), rand_input({3, 4}), rand_input({4})};
                      },
                      [](const Inputs& in) { return where(in[0], in[1], in[2]); }));
  v.push_back(op_case("where", "where_float_mask_scalar",
                      [] {
                        return Inputs{Tensor::from_vector<double>({0, 1, 0, 0, 0.5, 1}, {2, 3}), rand_input({}),
                                      rand_input({2, 1})};
                      },
                      [](const Inputs& in) { return where(in[0], in[1], in[2]); }));
  v.push_back(op_case("masked_fill", "masked_fill",
                      [] { return Inputs{rand_input({3, 4}), ints({1, 0, 0, 1, 0, 0, 0, 1, 1, 1, 0, 0}, {3, 4})}; },
                      [](const Inputs& in) { return masked_fill(in[0], in[1], -2.5); }, true));
  // Each evaluation reseeds, so every call of fn draws the same mask.
  v.push_back(op_case("dropout", "dropout", [] { return Inputs{rand_input({4, 5})}; },
                      [](const Inputs& in) {
                        manual_seed(7);
                        return dropout(in[0], 0.4, true);
                      }));
}

}  // namespace geograd::testing
