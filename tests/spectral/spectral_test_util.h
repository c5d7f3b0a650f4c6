#pragma once
// Helpers of the spectral tests: rigid motions and scalings of a mesh, dense views.
#include <Eigen/Dense>

#include "geograd/spectral/laplacian.h"
#include "recon/test_meshes.h"

namespace geograd::testing {

// A fixed proper rotation (about the axis (1, 2, 3) by 0.7 rad).
inline Eigen::Matrix3d test_rotation() {
  return Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
}

// p -> s R p + t for every vertex.
inline io::TriangleSoup moved(io::TriangleSoup mesh, const Eigen::Matrix3d& r, const Eigen::Vector3d& t, double s = 1) {
  for (int64_t v = 0; v < mesh.num_vertices(); ++v) {
    Eigen::Map<Eigen::Vector3d> p(&mesh.vertices[3 * v]);
    p = s * (r * p) + t;
  }
  return mesh;
}

inline Eigen::MatrixXd dense(const spectral::SparseMatrix& m) { return Eigen::MatrixXd(m); }

inline Eigen::MatrixX3d positions(const io::TriangleSoup& mesh) {
  return Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>(mesh.vertices.data(),
                                                                                      mesh.num_vertices(), 3);
}

}  // namespace geograd::testing
