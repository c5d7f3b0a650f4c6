// DiffusionNet's precompute against the reference's (tests/golden/make_spectral_goldens.py)
// on one real mesh: every operator, the eigenbasis (up to each eigenvector's sign)
// and the heat kernel signatures.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "geograd/io/mesh_io.h"
#include "geograd/spectral/heat_kernel.h"
#include "geograd/spectral/operator_cache.h"
#include "golden/golden_util.h"

namespace geograd::spectral {
namespace {

double max_abs(const Eigen::MatrixXd& m) { return m.cwiseAbs().maxCoeff(); }

TEST(SpectralGolden, OperatorsMatchTheReference) {
  const io::TriangleSoup mesh = io::read_mesh(std::string(GEOGRAD_REPO_DATA) + "/shrec_16_mini/alien/test/T124.obj");
  const OperatorOptions options{32};
  // The reader checks that the file holds this very mesh (vertices and faces, in order).
  const Operators want = operators_from_file(golden::read_golden("spectral_operators.safetensors"), mesh, options,
                                             "spectral_operators.safetensors");
  const Operators got = compute_operators(mesh, options);

  EXPECT_LT((got.mass - want.mass).cwiseAbs().maxCoeff(), 1e-14 * want.mass.maxCoeff());
  EXPECT_LT(max_abs(got.frames.x - want.frames.x), 1e-12);
  EXPECT_LT(max_abs(got.frames.y - want.frames.y), 1e-12);
  EXPECT_LT(max_abs(got.frames.normal - want.frames.normal), 1e-12);
  // The reference rounds its sparse matrices' values to float32.
  const double f32 = 2 * std::numeric_limits<float>::epsilon();
  EXPECT_LT(max_abs(Eigen::MatrixXd(got.laplacian - want.laplacian)), f32 * max_abs(Eigen::MatrixXd(want.laplacian)));
  EXPECT_LT(max_abs(Eigen::MatrixXd(got.gradient.x - want.gradient.x)), f32 * max_abs(Eigen::MatrixXd(want.gradient.x)));
  EXPECT_LT(max_abs(Eigen::MatrixXd(got.gradient.y - want.gradient.y)), f32 * max_abs(Eigen::MatrixXd(want.gradient.y)));

  EXPECT_LT((got.basis.values - want.basis.values).cwiseAbs().maxCoeff(), 1e-9 * want.basis.values.maxCoeff());
  for (Eigen::Index j = 0; j < 32; ++j) {
    const double sign = got.basis.vectors.col(j).dot(want.basis.vectors.col(j)) < 0 ? -1 : 1;
    EXPECT_LT((sign * got.basis.vectors.col(j) - want.basis.vectors.col(j)).cwiseAbs().maxCoeff(),
              1e-7 * want.basis.vectors.col(j).cwiseAbs().maxCoeff())
        << "eigenvector " << j << " (lambda " << want.basis.values[j] << ")";
  }
  const Tensor hks = golden::read_golden("spectral_operators.safetensors").tensors.at("hks");
  const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> want_hks(
      hks.data<double>(), mesh.num_vertices(), 16);
  const Eigen::MatrixXd got_hks = heat_kernel_signatures(got.basis, hks_times(16));
  EXPECT_LT(max_abs(got_hks - want_hks), 1e-9 * max_abs(want_hks));
}

}  // namespace
}  // namespace geograd::spectral
