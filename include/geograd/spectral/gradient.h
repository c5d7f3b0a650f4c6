#pragma once
// DiffusionNet's per-vertex gradient operators: for a function f on the vertices,
// (grad_x f)_i and (grad_y f)_i are the components, in vertex i's tangent frame,
// of the least-squares gradient fitted to the differences f_j - f_i over i's
// neighbours j (the 1-ring on a mesh):
//   E = [e_ij . X_i, e_ij . Y_i]_j    (n x 2, e_ij = p_j - p_i)
//   g = (E^T E + 1e-5 I)^{-1} E^T (f_N - f_i)
// The reference stores them as one complex matrix, grad_x + i grad_y. A vertex
// with no neighbours has zero rows.
#include "geograd/spectral/tangent_frames.h"

namespace geograd::spectral {

struct GradientOperators {
  SparseMatrix x, y;  // V x V each
};

GradientOperators gradient_operators(const io::TriangleSoup& mesh, const TangentFrames& frames);

}  // namespace geograd::spectral
