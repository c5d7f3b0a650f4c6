#pragma once
// The cotan Laplacian and the lumped vertex mass of a triangle mesh, as
// DiffusionNet's reference builds them (potpourri3d's cotan_laplacian and
// vertex_areas): the weak, positive semi-definite Laplacian
//   L_ij = -1/2 (cot a_ij + cot b_ij)   for each edge ij (a, b the opposite angles)
//   L_ii = -sum_j L_ij
// with cot = dot / (|cross| + 1e-10), so a zero-area face adds huge but finite
// weights instead of NaN; and the mass of a vertex, a third of the area of its
// faces (barycentric cells). L phi = lambda M phi then approximates the
// Laplace-Beltrami eigenproblem, -Delta phi = lambda phi.
// spectral/ is the one layer whose public headers include Eigen's sparse module:
// its operators are sparse matrices.
#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "geograd/io/mesh_io.h"

namespace geograd::spectral {

using SparseMatrix = Eigen::SparseMatrix<double>;  // column-major, int indices

// V x V, symmetric, rows summing to 0. Every edge of a face is stored, even one
// whose weight happens to be 0, so the pattern is the 1-ring graph plus the diagonal.
SparseMatrix cotan_laplacian(const io::TriangleSoup& mesh);
// V: a third of the incident faces' areas (0 for a vertex in no face).
Eigen::VectorXd vertex_areas(const io::TriangleSoup& mesh);

// Throws geograd::Error naming the mesh unless its faces are triangles with
// indices in range and its coordinates finite.
void check_triangle_mesh(const io::TriangleSoup& mesh, const char* op);

}  // namespace geograd::spectral
