#pragma once
// The shape of many triangles of a point set at once, for losses on triangle
// quality: per triangle (a, b, c), twice its area |ab x ac| and the cosines of its
// angles at a, b and c. One fused op instead of a dozen slices and products: the
// differentiable remesher evaluates it on every candidate triangle at every step.
#include <vector>

#include "geograd/recon/op_registry.h"

namespace geograd {
namespace ops {

// points (n, 3), corners int32 (m, 3) rows of points -> (m, 4): twice the area, then
// cos at corner 0, 1, 2. A triangle with a zero-length side gives cosines of 0 and
// no gradient through them; one of zero area gives no gradient through its area.
struct TriangleShape {
  static constexpr const char* name = "triangle_shape";
  Tensor points, corners;
  Tensor forward(const Tensor& points, const Tensor& corners);
  std::vector<Tensor> backward(const Tensor& g, Needs n);
};

}  // namespace ops

namespace recon {

inline Tensor triangle_shape(const Tensor& points, const Tensor& corners) {
  return record(ops::TriangleShape{}, points, corners.detach());
}

}  // namespace recon
}  // namespace geograd
