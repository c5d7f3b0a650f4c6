#include "geograd/spectral/gradient.h"

#include <Eigen/LU>

#include <algorithm>
#include <vector>

#include "geograd/core/error.h"
#include "mesh_geometry.h"

namespace geograd::spectral {

namespace {

constexpr double kLeastSquaresEps = 1e-5;  // the reference's eps_reg

// Each vertex's neighbours through the faces' edges, ascending, without itself.
std::vector<std::vector<int32_t>> one_rings(const io::TriangleSoup& mesh) {
  std::vector<std::vector<int32_t>> ring(static_cast<size_t>(mesh.num_vertices()));
  for (int64_t f = 0; f < mesh.num_faces(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int32_t a = mesh.faces[3 * f + c], b = mesh.faces[3 * f + (c + 1) % 3];
      if (a == b) continue;
      ring[a].push_back(b);
      ring[b].push_back(a);
    }
  for (auto& r : ring) {
    std::sort(r.begin(), r.end());
    r.erase(std::unique(r.begin(), r.end()), r.end());
  }
  return ring;
}

}  // namespace

GradientOperators gradient_operators(const io::TriangleSoup& mesh, const TangentFrames& frames) {
  check_triangle_mesh(mesh, "gradient_operators");
  const int64_t nv = mesh.num_vertices();
  GEOGRAD_CHECK(frames.x.rows() == nv && frames.y.rows() == nv, "gradient_operators: ", mesh.source, ": frames for ",
                frames.x.rows(), " vertices, the mesh has ", nv);
  const auto rings = one_rings(mesh);
  std::vector<Eigen::Triplet<double>> gx, gy;
  for (int32_t i = 0; i < nv; ++i) {
    const auto& ring = rings[i];
    const Eigen::Index n = static_cast<Eigen::Index>(ring.size());
    if (n == 0) continue;
    const Eigen::Vector3d pi = mesh_geometry::position(mesh, i);
    Eigen::MatrixX2d edges(n, 2);
    for (Eigen::Index r = 0; r < n; ++r) {
      const Eigen::Vector3d e = mesh_geometry::position(mesh, ring[r]) - pi;
      edges(r, 0) = e.dot(frames.x.row(i));
      edges(r, 1) = e.dot(frames.y.row(i));
    }
    const Eigen::Matrix2d normal = edges.transpose() * edges + kLeastSquaresEps * Eigen::Matrix2d::Identity();
    const Eigen::Matrix2Xd fit = normal.inverse() * edges.transpose();  // 2 x n: the weights of f_j - f_i
    for (Eigen::Index r = 0; r < n; ++r) {
      gx.emplace_back(i, ring[r], fit(0, r));
      gy.emplace_back(i, ring[r], fit(1, r));
    }
    const Eigen::Vector2d self = -fit.rowwise().sum();
    gx.emplace_back(i, i, self[0]);
    gy.emplace_back(i, i, self[1]);
  }
  GradientOperators grad{SparseMatrix(nv, nv), SparseMatrix(nv, nv)};
  grad.x.setFromTriplets(gx.begin(), gx.end());
  grad.y.setFromTriplets(gy.begin(), gy.end());
  return grad;
}

}  // namespace geograd::spectral
