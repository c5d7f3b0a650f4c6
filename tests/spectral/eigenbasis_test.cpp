#include "geograd/spectral/eigenbasis.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "geograd/core/error.h"
#include "spectral/spectral_test_util.h"

namespace geograd::spectral {
namespace {

Eigenbasis basis_of(const io::TriangleSoup& mesh, int k) {
  return smallest_eigenpairs(cotan_laplacian(mesh), vertex_areas(mesh), k, mesh.source);
}

void expect_orthonormal_eigenpairs(const io::TriangleSoup& mesh, const Eigenbasis& b) {
  const SparseMatrix l = cotan_laplacian(mesh);
  const Eigen::VectorXd m = vertex_areas(mesh);
  const Eigen::MatrixXd gram = b.vectors.transpose() * m.asDiagonal() * b.vectors;
  EXPECT_LT((gram - Eigen::MatrixXd::Identity(gram.rows(), gram.cols())).cwiseAbs().maxCoeff(), 1e-8) << mesh.source;
  // L phi - lambda M phi, against the size of M phi; the solve's 1e-8 I shift is in the tolerance.
  const Eigen::MatrixXd residual = l * b.vectors - m.asDiagonal() * b.vectors * b.values.asDiagonal();
  const double scale = (m.asDiagonal() * b.vectors).cwiseAbs().maxCoeff() * std::max(1.0, b.values.maxCoeff());
  EXPECT_LT(residual.cwiseAbs().maxCoeff(), 1e-6 * scale) << mesh.source;
  for (Eigen::Index j = 1; j < b.values.size(); ++j) EXPECT_LE(b.values[j - 1], b.values[j]);
  EXPECT_GE(b.values.minCoeff(), 0);
}

// The unit sphere: lambda = l (l + 1), 2l + 1 times. The cotan discretisation
// converges at second order: each refinement about quarters the error.
TEST(Eigenbasis, SphereSpectrumConvergesToSphericalHarmonics) {
  double previous_error = 1;
  for (int level : {2, 3, 4}) {
    const io::TriangleSoup sphere = testing::icosphere(level);
    const Eigenbasis b = basis_of(sphere, 25);
    expect_orthonormal_eigenpairs(sphere, b);
    EXPECT_LT(b.values[0], 1e-5);  // the solve's 1e-8 I over a vertex's mass
    double error = 0;
    int j = 1;
    for (int l = 1; l <= 4; ++l)
      for (int m = 0; m < 2 * l + 1; ++m, ++j) error = std::max(error, std::abs(b.values[j] / (l * (l + 1)) - 1));
    EXPECT_LT(error, previous_error / 3) << "level " << level;
    previous_error = error;
  }
  EXPECT_LT(previous_error, 0.01);
}

TEST(Eigenbasis, EachComponentAddsAZeroEigenvalue) {
  const io::TriangleSoup three = testing::concat(testing::concat(testing::icosphere(2), testing::torus(12, 8)),
                                                 testing::box(5, 6));
  const Eigenbasis b = basis_of(three, 10);
  expect_orthonormal_eigenpairs(three, b);
  for (int j = 0; j < 3; ++j) EXPECT_LT(b.values[j], 1e-5) << j;
  EXPECT_GT(b.values[3], 0.1);
  // The null space is spanned by the components' indicator functions.
  const Eigen::MatrixXd null = b.vectors.leftCols(3);
  const Eigen::Index n_sphere = testing::icosphere(2).num_vertices();
  Eigen::VectorXd indicator = Eigen::VectorXd::Zero(three.num_vertices());
  indicator.head(n_sphere).setOnes();
  const Eigen::VectorXd m = vertex_areas(three);
  const Eigen::VectorXd projected = null * (null.transpose() * m.asDiagonal() * indicator);
  EXPECT_LT((projected - indicator).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(Eigenbasis, InvariantToRigidMotionAndScaledByOneOverTheSquare) {
  const io::TriangleSoup mesh = testing::torus(16, 10);
  const Eigenbasis a = basis_of(mesh, 12);
  const Eigenbasis b = basis_of(testing::moved(mesh, testing::test_rotation(), Eigen::Vector3d(1, 2, 3)), 12);
  EXPECT_LT((a.values - b.values).cwiseAbs().maxCoeff(), 1e-8 * a.values.maxCoeff());
  // Twice the size: a quarter of the eigenvalues (but the first, the solve's shift), and
  // M-orthonormal vectors half as large (the constant one, 1 / sqrt(area), has no
  // repeated eigenvalue's arbitrary choice in it).
  const Eigenbasis c = basis_of(testing::moved(mesh, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), 2), 12);
  EXPECT_LT((c.values.tail(11) - a.values.tail(11) / 4).cwiseAbs().maxCoeff(), 1e-6 * a.values.maxCoeff());
  EXPECT_NEAR(c.vectors.col(0).maxCoeff(), a.vectors.col(0).maxCoeff() / 2, 1e-9);
  EXPECT_NEAR(a.vectors.col(0).maxCoeff(), 1 / std::sqrt(vertex_areas(mesh).sum()), 1e-9);
}

// The reference shape's degenerate cases: a zero-area face, a vertex in no face,
// two vertices at the same place, and an edge in three faces.
TEST(Eigenbasis, DegenerateAndNonManifoldMeshesSolve) {
  io::TriangleSoup mesh = testing::icosphere(2);
  const int32_t nv = static_cast<int32_t>(mesh.num_vertices());
  mesh.vertices.insert(mesh.vertices.end(), mesh.vertices.begin(), mesh.vertices.begin() + 3);  // a copy of vertex 0
  mesh.vertices.insert(mesh.vertices.end(), {0, 0, 0});  // in no face
  mesh.vertices.insert(mesh.vertices.end(), {0, 0, 2});  // the tip of a fin on edge (0, 11)
  const int32_t copy = nv, tip = nv + 2;
  mesh.faces.insert(mesh.faces.end(), {0, copy, 11,  0, 11, tip});  // zero-area face; a third face on an edge
  mesh.source = "degenerate";
  const SparseMatrix l = cotan_laplacian(mesh);
  Eigen::VectorXd m = vertex_areas(mesh);
  m.array() += 1e-8 * m.mean();  // as operators.h does: the isolated vertex needs a mass
  const Eigenbasis b = smallest_eigenpairs(l, m, 16, mesh.source);
  const Eigen::MatrixXd gram = b.vectors.transpose() * m.asDiagonal() * b.vectors;
  EXPECT_LT((gram - Eigen::MatrixXd::Identity(16, 16)).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_TRUE(b.values.allFinite());
}

TEST(Eigenbasis, FailuresNameTheMeshAndTheProblem) {
  const io::TriangleSoup mesh = testing::icosphere(1);
  const SparseMatrix l = cotan_laplacian(mesh);
  const Eigen::VectorXd m = vertex_areas(mesh);
  auto expect_error = [](const std::function<void()>& fn, const std::string& part) {
    try {
      fn();
      ADD_FAILURE() << "expected an Error with '" << part << "'";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  expect_error([&] { smallest_eigenpairs(l, m, 42, "ico.obj"); }, "ico.obj: 42 eigenpairs asked of a mesh with 42 vertices");
  expect_error([&] { smallest_eigenpairs(l, Eigen::VectorXd::Zero(42), 4, "ico.obj"); }, "positive finite mass");
  // A NaN in the Laplacian defeats every regularised retry.
  SparseMatrix broken = l;
  broken.coeffRef(3, 3) = std::nan("");
  expect_error([&] { smallest_eigenpairs(broken, m, 4, "ico.obj"); }, "ico.obj: the eigensolve for 4 eigenpairs failed 5 times");
  EXPECT_EQ(smallest_eigenpairs(l, m, 0, "ico.obj").vectors.cols(), 0);
}

}  // namespace
}  // namespace geograd::spectral
