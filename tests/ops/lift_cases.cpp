// Gradcheck cases of recon's lift: 3-D positions lifted from a two-triangle chart,
// several points per triangle, and faces found by recon::UvLocator on a fan.
#include <cmath>

#include "geograd/recon/lift.h"
#include "geograd/recon/uv_locate.h"
#include "ops/op_case.h"

namespace geograd::testing {

namespace {
// A unit square in UV split along its diagonal, and a 6-triangle fan around the origin.
Tensor square_uv() { return Tensor::from_vector<double>({0, 0, 1, 0, 1, 1, 0, 1}, Shape{4, 2}); }
Tensor square_triangles() { return ints({0, 1, 2, 0, 2, 3}, {2, 3}); }

std::vector<double> fan_uv() {
  std::vector<double> uv = {0, 0};
  for (int k = 0; k < 6; ++k) uv.push_back(std::cos(1.0472 * k + 0.1)), uv.push_back(std::sin(1.0472 * k + 0.2));
  return uv;
}
std::vector<int32_t> fan_triangles() {
  std::vector<int32_t> t;
  for (int k = 0; k < 6; ++k) t.insert(t.end(), {0, 1 + k, 1 + (k + 1) % 6});
  return t;
}
}  // namespace

void add_lift_cases(std::vector<GradCase>& v) {
  v.push_back(op_case(
      "lift", "lift_positions_two_triangles",
      [] {
        Tensor uv = Tensor::from_vector<double>({0.6, 0.2, 0.3, 0.7, 0.8, 0.5, 0.1, 0.4, 0.45, 0.3}, Shape{5, 2});
        uv.set_requires_grad();
        return Inputs{uv, rand_input({4, 3})};
      },
      [](const Inputs& in) {
        return recon::lift(in[0], in[1], square_uv(), square_triangles(), ints({0, 1, 0, 1, 0}, {5}));
      }));
  v.push_back(op_case(
      "lift", "lift_located_in_a_fan",
      [] {
        Tensor uv = Tensor::from_vector<double>({0.2, 0.1, -0.3, 0.35, -0.4, -0.2, 0.1, -0.5, 0.5, 0.3, 0.05, 0.02},
                                                Shape{6, 2});
        uv.set_requires_grad();
        return Inputs{uv, rand_input({7, 2})};
      },
      [](const Inputs& in) {
        const recon::UvLocator locator(fan_uv(), fan_triangles());
        const Tensor p = in[0].detach();
        const recon::UvLocation at =
            locator.locate(std::vector<double>(p.data<double>(), p.data<double>() + p.numel()));
        const Tensor face = Tensor::from_vector(at.face, Shape{static_cast<int64_t>(at.face.size())});
        return recon::lift(in[0], in[1], Tensor::from_vector(fan_uv(), Shape{7, 2}),
                           Tensor::from_vector(fan_triangles(), Shape{6, 3}), face);
      }));
}

}  // namespace geograd::testing
