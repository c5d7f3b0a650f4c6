#include "geograd/spectral/gradient.h"

#include <gtest/gtest.h>

#include "spectral/spectral_test_util.h"

namespace geograd::spectral {
namespace {

// The per-vertex gradient as a 3-D vector: gx X + gy Y.
Eigen::MatrixX3d gradient_vectors(const io::TriangleSoup& mesh, const Eigen::VectorXd& f) {
  const TangentFrames frames = tangent_frames(mesh);
  const GradientOperators g = gradient_operators(mesh, frames);
  const Eigen::VectorXd gx = g.x * f, gy = g.y * f;
  return gx.asDiagonal() * frames.x + gy.asDiagonal() * frames.y;
}

TEST(TangentFrames, OrthonormalRightHandedAroundTheNormal) {
  const io::TriangleSoup mesh = testing::torus(12, 7);
  const TangentFrames f = tangent_frames(mesh);
  for (Eigen::Index v = 0; v < f.x.rows(); ++v) {
    Eigen::Matrix3d basis;
    basis << f.x.row(v), f.y.row(v), f.normal.row(v);
    EXPECT_LT((basis * basis.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-5);
    EXPECT_NEAR(basis.determinant(), 1, 1e-5);
  }
  // On the torus the normals point away from the core circle.
  const Eigen::MatrixX3d p = testing::positions(mesh);
  for (Eigen::Index v = 0; v < p.rows(); ++v) {
    Eigen::Vector3d core(p(v, 0), p(v, 1), 0);
    core.normalize();
    EXPECT_GT(f.normal.row(v).dot(p.row(v) - core.transpose()), 0) << v;
  }
}

// A linear function's least-squares gradient is exact up to the 1e-5 regulariser
// (here relative 1e-5: the grid's spacing is 1).
TEST(GradientOperators, ExactOnLinearFunctionsOfAFlatGrid) {
  const io::TriangleSoup grid = testing::open_grid(8, 8);
  const Eigen::Vector3d a(0.3, -1.2, 0);
  const Eigen::VectorXd f = testing::positions(grid) * a;
  const Eigen::MatrixX3d g = gradient_vectors(grid, f);
  for (Eigen::Index v = 0; v < g.rows(); ++v) EXPECT_LT((g.row(v) - a.transpose()).norm(), 1e-4 * a.norm()) << v;
  // Constants have no gradient: every row sums to 0.
  const GradientOperators ops = gradient_operators(grid, tangent_frames(grid));
  EXPECT_LT((ops.x * Eigen::VectorXd::Ones(g.rows())).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((ops.y * Eigen::VectorXd::Ones(g.rows())).cwiseAbs().maxCoeff(), 1e-12);
}

// On a tilted plane in 3-D, a linear function's gradient is its coefficient
// vector projected onto the plane.
TEST(GradientOperators, ExactOnAPlaneIn3D) {
  const Eigen::Matrix3d r = testing::test_rotation();
  const io::TriangleSoup plane = testing::moved(testing::open_grid(8, 8), r, Eigen::Vector3d(1, 2, 3));
  const Eigen::Vector3d a(0.5, 2, -1), n = r.col(2);
  const Eigen::MatrixX3d g = gradient_vectors(plane, testing::positions(plane) * a);
  const Eigen::RowVector3d expected = (a - a.dot(n) * n).transpose();
  for (Eigen::Index v = 0; v < g.rows(); ++v) EXPECT_LT((g.row(v) - expected).norm(), 1e-4 * a.norm()) << v;
}

// Rotating the mesh rotates every gradient vector with it, though the frames'
// X axes (chosen against e1) do not simply rotate.
TEST(GradientOperators, EquivariantUnderRotation) {
  const io::TriangleSoup mesh = testing::torus(14, 9);
  Eigen::VectorXd f(mesh.num_vertices());
  for (Eigen::Index v = 0; v < f.size(); ++v) f[v] = std::sin(1.7 * v) + 0.1 * v;
  const Eigen::Matrix3d r = testing::test_rotation();
  const Eigen::MatrixX3d g = gradient_vectors(mesh, f);
  const Eigen::MatrixX3d g_rotated = gradient_vectors(testing::moved(mesh, r, Eigen::Vector3d(4, 0, -1)), f);
  EXPECT_LT((g_rotated - g * r.transpose()).cwiseAbs().maxCoeff(), 1e-9 * g.cwiseAbs().maxCoeff());
}

}  // namespace
}  // namespace geograd::spectral
