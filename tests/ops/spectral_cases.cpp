// Gradcheck cases of spectral/'s ops (DiffusionNet): the sparse product with a
// random rectangular matrix (empty rows included), and the learned spectral
// diffusion on a real eigenbasis (a small grid's), in x and the times together
// and at times near 0 where the gradient in t must not vanish.
#include "geograd/core/random.h"
#include "geograd/spectral/operators.h"
#include "geograd/spectral/operator_tensors.h"
#include "ops/op_case.h"

namespace geograd::testing {

namespace {

spectral::SparseMatrix random_sparse(int64_t rows, int64_t cols) {
  Rng rng(7);
  std::vector<Eigen::Triplet<double>> entries;
  for (int64_t i = 0; i < rows; ++i) {
    if (i == 1) continue;  // an empty row
    for (int64_t j = 0; j < cols; ++j)
      if (rng.uniform(0, 1) < 0.4) entries.emplace_back(static_cast<int>(i), static_cast<int>(j), rng.uniform(-1, 1));
  }
  spectral::SparseMatrix m(rows, cols);
  m.setFromTriplets(entries.begin(), entries.end());
  return m;
}

// A 4 x 4 vertex grid of the unit square, its first 6 eigenpairs.
const spectral::SpectralBasis& grid_basis() {
  static const spectral::SpectralBasis basis = [] {
    io::TriangleSoup grid;
    grid.source = "grid";
    const int n = 4;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) grid.vertices.insert(grid.vertices.end(), {j / 3.0, i / 3.0, 0.0});
    for (int i = 0; i + 1 < n; ++i)
      for (int j = 0; j + 1 < n; ++j) {
        const int a = i * n + j, b = a + 1, c = a + n, d = c + 1;
        grid.faces.insert(grid.faces.end(), {a, b, d, a, d, c});
      }
    spectral::OperatorOptions options;
    options.eigenpairs = 6;
    return spectral::operator_tensors(spectral::compute_operators(grid, options), DType::F64).basis;
  }();
  return basis;
}

}  // namespace

void add_spectral_cases(std::vector<GradCase>& v) {
  v.push_back(op_case(
      "sparse_product", "sparse_product_rectangular", [] { return Inputs{rand_input({5, 3})}; },
      [](const Inputs& in) {
        static const auto op = spectral::sparse_operator(random_sparse(4, 5));
        return spectral::sparse_product(op, in[0]);
      }));
  v.push_back(op_case(
      "spectral_diffusion", "spectral_diffusion_x_and_time",
      [] { return Inputs{rand_input({16, 3}), rand_input({3}, 0.01, 0.3)}; },
      [](const Inputs& in) { return spectral::spectral_diffusion(in[0], in[1], grid_basis()); }));
  v.push_back(op_case(
      "spectral_diffusion", "spectral_diffusion_time_near_zero",
      [] { return Inputs{constant({16, 2}), rand_input({2}, 1e-8, 1e-6)}; },
      [](const Inputs& in) { return spectral::spectral_diffusion(in[0], in[1], grid_basis()); }));
}

}  // namespace geograd::testing
