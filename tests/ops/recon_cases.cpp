// Gradcheck cases of recon's ops: the three stages of the soft regular triangulation
// (on random inputs, and on real neighbourhoods through the whole chain), the
// triangle shapes the remesher's losses read, and the backward clip the stages are
// chained with (with a bound it never reaches).
#include <cmath>

#include "geograd/core/random.h"
#include "geograd/ops/backward_clip.h"
#include "geograd/ops/elementwise.h"
#include "geograd/recon/inclusion_score.h"
#include "geograd/recon/triangle_shape.h"
#include "ops/op_case.h"

namespace geograd::testing {

namespace {
// The same jittered 3 x 3 grid with small weights on every call: every
// neighbourhood well-posed.
Inputs jittered_grid() {
  Rng rng(7);
  Tensor p = Tensor::empty({9, 2}, DType::F64), w = Tensor::empty({9}, DType::F64);
  for (int i = 0; i < 9; ++i) {
    p.data<double>()[2 * i] = i % 3 + rng.uniform(-0.1, 0.1);
    p.data<double>()[2 * i + 1] = i / 3 + rng.uniform(-0.1, 0.1);
    w.data<double>()[i] = rng.uniform(0.0, 0.02);
  }
  p.set_requires_grad(), w.set_requires_grad();
  return {p, w};
}

// Half-planes (2, 4, 3) with normals ~45 degrees apart: the vertices of every pair
// stay well-conditioned (a near-parallel pair makes finite differences useless).
Tensor spread_half_planes() {
  Tensor h = rand_input({2, 4, 3});
  double* ph = h.data<double>();
  for (int l = 0; l < 8; ++l) {
    const double angle = (l % 4) * M_PI / 4 + 0.1 * ph[3 * l];
    ph[3 * l] = std::cos(angle), ph[3 * l + 1] = std::sin(angle);
  }
  return h;
}

// Chosen once: the choice carries no gradient.
const recon::InclusionCandidates& grid_candidates(const recon::InclusionOptions& o) {
  static const recon::InclusionCandidates c = [&] {
    const Inputs in = jittered_grid();
    return recon::inclusion_candidates(in[0], in[1], o);
  }();
  return c;
}
}  // namespace

void add_recon_cases(std::vector<GradCase>& v) {
  v.push_back(op_case(
      "power_bisectors", "power_bisectors_random",
      [] { return Inputs{rand_input({5, 2}), rand_input({5}, 0.0, 0.05)}; },
      [](const Inputs& in) {
        const Tensor nb = ints({1, 2, 3, 0, 2, 4, 0, 1, 3, 4, 2, 1, 3, 0, 1}, {5, 3});
        return recon::power_bisectors(in[0], in[1], nb);
      }));
  v.push_back(op_case(
      "power_vertices", "power_vertices_random", [] { return Inputs{spread_half_planes()}; },
      [](const Inputs& in) {
        const Tensor pairs = ints({0, 1, 2, 3, 1, 3, 0, 2, 1, 2, 0, 3}, {2, 3, 2});
        return recon::power_vertices(in[0], pairs);
      }));
  v.push_back(op_case(
      "reduced_cell_distance", "reduced_cell_distance_random",
      [] { return Inputs{rand_input({2, 3, 2}), rand_input({2, 5, 3})}; },
      [](const Inputs& in) {
        const Tensor pairs = ints({0, 1, 2, 4, 1, 3, 3, 4, 0, 2, 1, 2}, {2, 3, 2});
        return recon::reduced_cell_distance(in[0], in[1], pairs);
      }));
  v.push_back(op_case(
      "inclusion_score", "inclusion_score_grid", [] { return jittered_grid(); },
      [](const Inputs& in) {
        recon::InclusionOptions o;
        o.neighbours = 6, o.candidates = 12, o.sharpness = 5, o.clip = 1e9;
        return recon::inclusion_score(in[0], in[1], grid_candidates(o), o);
      },
      true));
  v.push_back(op_case(
      "triangle_shape", "triangle_shape_shared_corners", [] { return Inputs{rand_input({5, 3})}; },
      [](const Inputs& in) {
        return recon::triangle_shape(in[0], ints({0, 1, 2, 2, 1, 3, 0, 3, 4, 4, 2, 0}, {4, 3}));
      }));
  v.push_back(op_case(
      "clip_backward_norm", "clip_backward_norm_unreached", [] { return Inputs{rand_input({3, 4})}; },
      [](const Inputs& in) { return clip_backward_norm(in[0] * in[0], 1e9); }));
}

}  // namespace geograd::testing
