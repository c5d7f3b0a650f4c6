#pragma once
// Lifting 2-D points of a chart's parameter domain to the surface: each point is
// the barycentric combination of per-vertex data (3-D positions, principal
// directions, curvatures, ...) over the UV triangle that holds it, as
// Differentiable Surface Triangulation lifts its optimised 2-D vertices.
#include "geograd/recon/op_registry.h"
#include "geograd/tensor/tensor.h"

namespace geograd {
namespace ops {

// uv: (n, 2); data: (V, C); uv_vertices: (V, 2), the chart's UV mesh; triangles:
// (F, 3) int32 rows of uv_vertices / data; face: (n) int32, the triangle of each
// point (from recon::UvLocator; constant) -> (n, C), out[i] = sum_k b_k(uv[i])
// data[triangles[face[i], k]] with b the barycentric coordinates of uv[i] in its
// triangle (affine in uv, so a point outside its triangle extrapolates).
// Differentiable in uv (db/duv is constant per triangle) and data; uv_vertices and
// triangles are constants. Backward to data sums g * b over the CSR reverse index
// of the corners in ascending (i, k): deterministic, no atomics.
struct Lift {
  static constexpr const char* name = "lift";
  Tensor uv, data, uv_vertices, triangles, face;
  Tensor forward(const Tensor& uv, const Tensor& data, const Tensor& uv_vertices, const Tensor& triangles,
                 const Tensor& face);
  std::vector<Tensor> backward(const Tensor& g, Needs n);
};

}  // namespace ops

namespace recon {

inline Tensor lift(const Tensor& uv, const Tensor& data, const Tensor& uv_vertices, const Tensor& triangles,
                   const Tensor& face) {
  return record(ops::Lift{}, uv, data, uv_vertices, triangles, face);
}

}  // namespace recon
}  // namespace geograd
