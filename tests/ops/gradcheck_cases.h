#pragma once
// The gradcheck case table: one or more cases per registered op (and for the
// composites). Each case makes its float64 inputs and the function to check.
#include <functional>
#include <string>
#include <vector>

#include "geograd/autograd/gradcheck.h"

namespace geograd::testing {

struct GradCase {
  std::string op;     // registry name (or composite name)
  std::string label;  // unique test label, [A-Za-z0-9_]
  std::function<std::vector<Tensor>()> make_inputs;
  GradcheckFn fn;
  GradcheckOptions options{};
  bool composite = false;
};

const std::vector<GradCase>& op_cases();

// Helpers for the case files.
Tensor rand_input(const Shape& s, double lo = -1.0, double hi = 1.0);  // float64, requires grad
Tensor away_from_zero(const Shape& s);  // |x| in [0.2, 1], random sign

// Case files register through these (one per op family).
void add_elementwise_cases(std::vector<GradCase>& out);
void add_linalg_shape_reduce_cases(std::vector<GradCase>& out);
void add_index_cases(std::vector<GradCase>& out);
void add_neighbor_cases(std::vector<GradCase>& out);
void add_norm_cases(std::vector<GradCase>& out);
void add_loss_cases(std::vector<GradCase>& out);
void add_mesh_cases(std::vector<GradCase>& out);  // tests/ops/mesh_cases.cpp
void add_edge_conv_cases(std::vector<GradCase>& out);  // tests/ops/edge_conv_cases.cpp
void add_points_cases(std::vector<GradCase>& out);  // tests/ops/points_cases.cpp
void add_fused_linear_norm_cases(std::vector<GradCase>& out);  // tests/ops/fused_linear_norm_cases.cpp
void add_recon_cases(std::vector<GradCase>& out);  // tests/ops/recon_cases.cpp
void add_lift_cases(std::vector<GradCase>& out);  // tests/ops/lift_cases.cpp
void add_spectral_cases(std::vector<GradCase>& out);  // tests/ops/spectral_cases.cpp
void add_graph_cases(std::vector<GradCase>& out);  // tests/ops/graph_cases.cpp

}  // namespace geograd::testing
