#include "geograd/spectral/operators.h"

namespace geograd::spectral {

namespace {
constexpr double kMassShift = 1e-8;  // of the mean vertex area, as the reference adds
}  // namespace

Operators compute_operators(const io::TriangleSoup& mesh, const OperatorOptions& options) {
  Operators ops;
  ops.laplacian = cotan_laplacian(mesh);
  ops.mass = vertex_areas(mesh);
  ops.mass.array() += kMassShift * ops.mass.mean();
  ops.basis = smallest_eigenpairs(ops.laplacian, ops.mass, options.eigenpairs, mesh.source);
  ops.frames = tangent_frames(mesh);
  ops.gradient = gradient_operators(mesh, ops.frames);
  return ops;
}

}  // namespace geograd::spectral
