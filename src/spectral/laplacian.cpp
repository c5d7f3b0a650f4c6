#include "geograd/spectral/laplacian.h"

#include <cmath>
#include <vector>

#include "geograd/core/error.h"
#include "mesh_geometry.h"

namespace geograd::spectral {

namespace {

// The reference's guard against a zero-area face (potpourri3d's denom_eps).
constexpr double kCotanDenominatorEps = 1e-10;

}  // namespace

void check_triangle_mesh(const io::TriangleSoup& mesh, const char* op) {
  GEOGRAD_CHECK(mesh.vertices.size() % 3 == 0 && mesh.faces.size() % 3 == 0, op, ": ", mesh.source,
                ": vertices and faces must come in triples");
  GEOGRAD_CHECK(mesh.num_vertices() > 0 && mesh.num_faces() > 0, op, ": ", mesh.source, ": the mesh has ",
                mesh.num_vertices(), " vertices and ", mesh.num_faces(), " faces");
  for (double x : mesh.vertices) GEOGRAD_CHECK(std::isfinite(x), op, ": ", mesh.source, ": a coordinate is not finite");
  for (size_t i = 0; i < mesh.faces.size(); ++i)
    GEOGRAD_CHECK(mesh.faces[i] >= 0 && mesh.faces[i] < mesh.num_vertices(), op, ": ", mesh.source, ": face ",
                  i / 3, " has vertex index ", mesh.faces[i], " outside [0, ", mesh.num_vertices(), ")");
}

SparseMatrix cotan_laplacian(const io::TriangleSoup& mesh) {
  check_triangle_mesh(mesh, "cotan_laplacian");
  const int64_t nv = mesh.num_vertices(), nf = mesh.num_faces();
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(static_cast<size_t>(12 * nf));
  for (int64_t f = 0; f < nf; ++f)
    for (int c = 0; c < 3; ++c) {
      // The weight of edge (i, j) from the angle at k, the corner opposite it.
      const int32_t i = mesh.faces[3 * f + c], j = mesh.faces[3 * f + (c + 1) % 3], k = mesh.faces[3 * f + (c + 2) % 3];
      const Eigen::Vector3d pk = mesh_geometry::position(mesh, k);
      const Eigen::Vector3d ki = mesh_geometry::position(mesh, i) - pk, kj = mesh_geometry::position(mesh, j) - pk;
      const double w = 0.5 * ki.dot(kj) / (ki.cross(kj).norm() + kCotanDenominatorEps);
      entries.insert(entries.end(), {{i, i, w}, {j, j, w}, {i, j, -w}, {j, i, -w}});
    }
  SparseMatrix laplacian(nv, nv);
  laplacian.setFromTriplets(entries.begin(), entries.end());  // sums the duplicates
  return laplacian;
}

Eigen::VectorXd vertex_areas(const io::TriangleSoup& mesh) {
  check_triangle_mesh(mesh, "vertex_areas");
  Eigen::VectorXd area = Eigen::VectorXd::Zero(mesh.num_vertices());
  for (int64_t f = 0; f < mesh.num_faces(); ++f) {
    const double third = mesh_geometry::face_cross(mesh, f).norm() / 6;
    for (int k = 0; k < 3; ++k) area[mesh.faces[3 * f + k]] += third;
  }
  return area;
}

}  // namespace geograd::spectral
