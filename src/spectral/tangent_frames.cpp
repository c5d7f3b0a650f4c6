#include "geograd/spectral/tangent_frames.h"

#include <cmath>

#include "mesh_geometry.h"

namespace geograd::spectral {

namespace {

constexpr double kNormaliseEps = 1e-6;  // the reference's normalize(divide_eps)

}  // namespace

Eigen::MatrixX3d vertex_normals(const io::TriangleSoup& mesh) {
  check_triangle_mesh(mesh, "vertex_normals");
  Eigen::MatrixX3d sum = Eigen::MatrixX3d::Zero(mesh.num_vertices(), 3);
  for (int64_t f = 0; f < mesh.num_faces(); ++f) {
    const Eigen::Vector3d raw = mesh_geometry::face_cross(mesh, f);
    const Eigen::Vector3d unit = raw / (raw.norm() + kNormaliseEps);
    for (int k = 0; k < 3; ++k) sum.row(mesh.faces[3 * f + k]) += unit.transpose();
  }
  for (Eigen::Index v = 0; v < sum.rows(); ++v) {
    const double length = sum.row(v).norm();
    if (length > 0 && std::isfinite(length))
      sum.row(v) /= length;
    else
      sum.row(v) = Eigen::RowVector3d(0, 0, 1);
  }
  return sum;
}

TangentFrames tangent_frames(const io::TriangleSoup& mesh) {
  TangentFrames frames;
  frames.normal = vertex_normals(mesh);
  const Eigen::Index nv = frames.normal.rows();
  frames.x.resize(nv, 3);
  frames.y.resize(nv, 3);
  for (Eigen::Index v = 0; v < nv; ++v) {
    const Eigen::Vector3d n = frames.normal.row(v).transpose();
    const Eigen::Vector3d candidate = std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    const Eigen::Vector3d tangent = candidate - candidate.dot(n) * n;
    const Eigen::Vector3d x = tangent / (tangent.norm() + kNormaliseEps);
    frames.x.row(v) = x.transpose();
    frames.y.row(v) = n.cross(x).transpose();
  }
  return frames;
}

}  // namespace geograd::spectral
