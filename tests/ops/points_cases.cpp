// Gradcheck cases of the point-cloud ops: interpolate (PointNet++ feature
// propagation) with real 3-NN weights, with repeated indices, and with K = 2.
#include "geograd/core/random.h"
#include "geograd/points/interpolate.h"
#include "ops/op_case.h"

namespace geograd::testing {

namespace {
// The same float64 cloud on every call (the function is evaluated many times).
Tensor fixed_cloud(uint64_t seed, const Shape& s) {
  Rng rng(seed);
  Tensor t = Tensor::empty(s, DType::F64);
  for (int64_t i = 0; i < t.numel(); ++i) t.data<double>()[i] = rng.uniform(-1, 1);
  return t;
}
}  // namespace

void add_points_cases(std::vector<GradCase>& v) {
  v.push_back(op_case(
      "interpolate", "interpolate_three_nn", [] { return Inputs{rand_input({2, 6, 4})}; },
      [](const Inputs& in) {
        const Tensor known = fixed_cloud(1, Shape{2, 6, 3}), unknown = fixed_cloud(2, Shape{2, 9, 3});
        return points::three_interpolate(unknown, known, in[0]);
      }));
  v.push_back(op_case(
      "interpolate", "interpolate_repeated_indices", [] { return Inputs{rand_input({1, 3, 2})}; },
      [](const Inputs& in) {
        const Tensor idx = ints({0, 0, 1, 2, 2, 2, 1, 0, 1, 0, 0, 0}, {1, 4, 3});
        const Tensor w = Tensor::from_vector<double>({0.5, 0.25, 0.25, 0.2, 0.3, 0.5, 0.6, 0.3, 0.1, 1, 0, 0},
                                                     Shape{1, 4, 3});
        return points::interpolate(in[0], idx, w);
      }));
  v.push_back(op_case(
      "interpolate", "interpolate_two_known", [] { return Inputs{rand_input({1, 2, 3})}; },
      [](const Inputs& in) {
        const Tensor known = Tensor::from_vector<double>({0, 0, 0, 1, 1, 0}, Shape{1, 2, 3});
        const Tensor unknown = Tensor::from_vector<double>({0.2, 0.1, 0, 0.9, 0.3, 0.5, -1, 0, 0}, Shape{1, 3, 3});
        return points::three_interpolate(unknown, known, in[0]);
      }));
}

}  // namespace geograd::testing
