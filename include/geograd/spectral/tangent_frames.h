#pragma once
// Per-vertex tangent frames, as DiffusionNet's reference builds them: the normal
// n is the normalised sum of the unit normals of the vertex's faces (not
// area-weighted); X is e1 projected to the tangent plane and normalised, or e2
// where |n . e1| >= 0.9; Y = n x X. A vertex with no usable face normal (in no
// face, or only in zero-area ones) gets n = +z: the reference wiggles such
// vertices at random and then draws a random normal.
#include "geograd/spectral/laplacian.h"

namespace geograd::spectral {

struct TangentFrames {
  Eigen::MatrixX3d x, y, normal;  // V x 3 each, orthonormal per row
};

Eigen::MatrixX3d vertex_normals(const io::TriangleSoup& mesh);
TangentFrames tangent_frames(const io::TriangleSoup& mesh);

}  // namespace geograd::spectral
