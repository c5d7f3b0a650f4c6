#include "geograd/spectral/heat_kernel.h"

#include <gtest/gtest.h>

#include <Eigen/SparseCholesky>
#include <cmath>

#include "geograd/core/error.h"
#include "geograd/spectral/operators.h"
#include "spectral/spectral_test_util.h"

namespace geograd::spectral {
namespace {

TEST(HeatKernelSignatures, TimesAreTheReferenceLogSpace) {
  const std::vector<double> t = hks_times(5);
  ASSERT_EQ(t.size(), 5u);
  EXPECT_NEAR(t[0], 0.01, 1e-15);
  EXPECT_NEAR(t[2], 0.1, 1e-15);
  EXPECT_NEAR(t[4], 1, 1e-15);
  EXPECT_THROW(hks_times(0), Error);
}

// On the unit sphere the heat kernel's diagonal is the same everywhere:
// k_t(x, x) = sum_l (2l + 1) / (4 pi) exp(-l (l + 1) t), here over l <= 4 as the
// 25 eigenpairs hold.
TEST(HeatKernelSignatures, SphereAgainstTheClosedForm) {
  const io::TriangleSoup sphere = testing::icosphere(4);
  const Operators ops = compute_operators(sphere, {25});
  const std::vector<double> times = {0.1, 0.3, 1};
  const Eigen::MatrixXd hks = heat_kernel_signatures(ops.basis, times);
  ASSERT_EQ(hks.rows(), sphere.num_vertices());
  ASSERT_EQ(hks.cols(), 3);
  for (size_t s = 0; s < times.size(); ++s) {
    double expected = 0;
    for (int l = 0; l <= 4; ++l) expected += (2 * l + 1) / (4 * M_PI) * std::exp(-l * (l + 1) * times[s]);
    EXPECT_LT((hks.col(s).array() / expected - 1).abs().maxCoeff(), 0.02) << "t = " << times[s];
  }
}

// Against heat diffused directly, by implicit Euler steps (M + dt L) u' = M u from a
// unit of heat at vertex x: u_x(t) / 1 -> k_t(x, x) as dt -> 0, with all modes.
TEST(HeatKernelSignatures, BumpySurfaceAgainstADirectHeatSolve) {
  io::TriangleSoup mesh = testing::icosphere(3);
  for (int64_t v = 0; v < mesh.num_vertices(); ++v) {
    Eigen::Map<Eigen::Vector3d> p(&mesh.vertices[3 * v]);
    p *= 1 + 0.15 * std::sin(3 * p.x()) * std::cos(2 * p.y());
  }
  const Operators ops = compute_operators(mesh, {128});
  const double t = 0.1;
  const Eigen::MatrixXd hks = heat_kernel_signatures(ops.basis, {t});
  const int steps = 2000;
  const SparseMatrix step = SparseMatrix(ops.mass.asDiagonal()) + (t / steps) * ops.laplacian;
  Eigen::SimplicialLDLT<SparseMatrix> solve(step);
  ASSERT_EQ(solve.info(), Eigen::Success);
  for (int x : {0, 100, 400}) {
    Eigen::VectorXd u = Eigen::VectorXd::Zero(mesh.num_vertices());
    u[x] = 1 / ops.mass[x];
    for (int i = 0; i < steps; ++i) {
      const Eigen::VectorXd heat = ops.mass.cwiseProduct(u);
      u = solve.solve(heat);
    }
    EXPECT_NEAR(hks(x, 0) / u[x], 1, 0.01) << "vertex " << x;
  }
}

}  // namespace
}  // namespace geograd::spectral
