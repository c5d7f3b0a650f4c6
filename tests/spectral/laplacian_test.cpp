#include "geograd/spectral/laplacian.h"

#include <gtest/gtest.h>

#include "geograd/core/error.h"
#include "spectral/spectral_test_util.h"

namespace geograd::spectral {
namespace {

using testing::dense;

TEST(CotanLaplacian, SymmetricRowsSumToZeroPositiveSemiDefinite) {
  for (const io::TriangleSoup& mesh : {testing::icosphere(2), testing::torus(16, 9), testing::open_grid(5)}) {
    const Eigen::MatrixXd l = dense(cotan_laplacian(mesh));
    EXPECT_LT((l - l.transpose()).cwiseAbs().maxCoeff(), 1e-12) << mesh.source;
    EXPECT_LT((l * Eigen::VectorXd::Ones(l.rows())).cwiseAbs().maxCoeff(), 1e-12) << mesh.source;
    const Eigen::VectorXd eig = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(l).eigenvalues();
    EXPECT_GT(eig.minCoeff(), -1e-10) << mesh.source;
    EXPECT_GT(eig[1], 1e-6) << mesh.source << ": one connected piece has a one-dimensional null space";
  }
}

// Right isosceles triangles: the diagonals' opposite angles are right (weight 0), the
// axis edges' are 45 degrees (weight (1 + 1) / 2 = 1), so inside the grid L is the
// 5-point stencil and M = h^2 for any spacing h.
TEST(CotanLaplacian, FlatGridIsTheFivePointStencil) {
  const int n = 6;
  const double size = 3, h = size / n;
  const io::TriangleSoup grid = testing::open_grid(n, size);
  const Eigen::MatrixXd l = dense(cotan_laplacian(grid));
  const Eigen::VectorXd mass = vertex_areas(grid);
  auto id = [&](int i, int j) { return j * (n + 1) + i; };
  for (int j = 1; j < n; ++j)
    for (int i = 1; i < n; ++i) {
      const int v = id(i, j);
      // To 1e-8: the cotan's 1e-10 guard in the denominator.
      EXPECT_NEAR(l(v, v), 4, 1e-8);
      for (int u : {id(i - 1, j), id(i + 1, j), id(i, j - 1), id(i, j + 1)}) EXPECT_NEAR(l(v, u), -1, 1e-8);
      EXPECT_NEAR(l.row(v).cwiseAbs().sum(), 8, 1e-8) << "only the four axis neighbours";
      EXPECT_NEAR(mass[v], h * h, 1e-12);
    }
  // The weak Laplacian of x^2 + y^2 is -4 per unit mass inside: -M^-1 L f = Delta f.
  const Eigen::MatrixX3d p = testing::positions(grid);
  const Eigen::VectorXd f = p.col(0).cwiseAbs2() + p.col(1).cwiseAbs2();
  const Eigen::VectorXd lf = l * f;
  for (int j = 1; j < n; ++j)
    for (int i = 1; i < n; ++i) EXPECT_NEAR(-lf[id(i, j)] / mass[id(i, j)], 4, 1e-8);
  EXPECT_NEAR(mass.sum(), size * size, 1e-12);
}

TEST(CotanLaplacian, InvariantToRigidMotionAndScaleChangesOnlyTheMass) {
  const io::TriangleSoup mesh = testing::torus(14, 8);
  const Eigen::MatrixXd l = dense(cotan_laplacian(mesh));
  const Eigen::VectorXd mass = vertex_areas(mesh);
  const io::TriangleSoup rigid = testing::moved(mesh, testing::test_rotation(), Eigen::Vector3d(3, -2, 5));
  EXPECT_LT((dense(cotan_laplacian(rigid)) - l).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT((vertex_areas(rigid) - mass).cwiseAbs().maxCoeff(), 1e-12);
  // Angles do not change with scale (but for the cotan's 1e-10 guard, relative to
  // twice a face's area, here 1e-2); areas go with its square.
  const double s = 2.5;
  const io::TriangleSoup scaled = testing::moved(mesh, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), s);
  EXPECT_LT((dense(cotan_laplacian(scaled)) - l).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_LT((vertex_areas(scaled) - s * s * mass).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(CotanLaplacian, ZeroAreaFaceGivesFiniteEntriesAndBadInputIsRefused) {
  // A sliver: three collinear corners.
  io::TriangleSoup sliver = testing::soup({0, 0, 0, 1, 0, 0, 2, 0, 0, 1, 1, 0}, {0, 1, 3, 1, 2, 3, 0, 2, 1}, "sliver");
  const Eigen::MatrixXd l = dense(cotan_laplacian(sliver));
  EXPECT_TRUE(l.allFinite());
  EXPECT_LT((l * Eigen::VectorXd::Ones(4)).cwiseAbs().maxCoeff(), 1e-3 * l.cwiseAbs().maxCoeff());
  io::TriangleSoup bad = testing::icosphere(0);
  bad.faces[4] = 99;
  try {
    cotan_laplacian(bad);
    ADD_FAILURE() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("icosphere: face 1 has vertex index 99"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace geograd::spectral
