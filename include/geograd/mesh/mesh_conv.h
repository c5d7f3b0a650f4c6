#pragma once
// MeshConv (the reference's models/layers/mesh_conv.py): a learned linear map
// of each edge's symmetric 1-ring features, one fused op (gather + symmetric
// functions + GEMM).
//
// weight[o][c * 5 + k] multiplies feature k of channel c, in the reference's
// order [e, a+c, b+d, |a-c|, |b-d|]: a PyTorch Conv2d(C, O, (1, 5)) weight
// (O, C, 1, 5) loads by reshape alone. The output does not change when the two
// faces swap, (a, b, c, d) -> (c, d, a, b).
//
// A missing neighbour (-1) reads zeros, as in the reference. Padded rows (all
// -1) therefore give W0 x[e] + bias; the reference's padded rows gather edge
// 0's features instead, a deliberate difference: garbage that depends on
// another edge has no place in a padded row.
//
// Inside, a block's 5C-wide rows are tap-major ([e | a+c | b+d | |a-c| | |b-d|],
// C channels each; the weight's columns are permuted to match once per call), so
// the gather and the scatter work on whole vectors of channels.
// Backward recomputes the 5C-wide rows block by block rather than keeping them
// (they would be 5x the input); d|u|/du is sign(u), 0 at 0. Deterministic: fixed
// blocks, the dX scatter runs serially within a mesh (meshes in parallel), and
// per-group dW partials are summed in a fixed order, so the bits do not depend
// on the thread count either -- except for a problem too small to split into
// blocks (or, backward, a batch of one mesh), whose GEMMs kernels::gemm may
// split across threads by itself.
#include "geograd/mesh/op_registry.h"

namespace geograd {
namespace ops {

// x: (B, E, C) edge features, channels-last; gemm: (B, E, 4) int32 neighbours
// (a, b, c, d) per edge, -1 where there is none; weight: (O, 5C); bias: (O) or
// undefined -> (B, E, O) = W0 x[e] + W1 (x[a] + x[c]) + W2 (x[b] + x[d]) +
// W3 |x[a] - x[c]| + W4 |x[b] - x[d]| + bias.
struct MeshConv {
  static constexpr const char* name = "mesh_conv";
  Tensor x, gemm;
  Tensor w_taps;  // the weight with its columns in tap order (k * C + c), for both passes
  bool has_bias = false;
  Tensor forward(const Tensor& input, const Tensor& neighbours, const Tensor& weight, const Tensor& bias);
  std::vector<Tensor> backward(const Tensor& g, Needs n);
};

}  // namespace ops

namespace mesh {

// The fused op above; see its shapes.
inline Tensor mesh_conv(const Tensor& x, const Tensor& gemm, const Tensor& weight, const Tensor& bias = Tensor()) {
  return record(ops::MeshConv{}, x, gemm, weight, bias);
}

}  // namespace mesh
}  // namespace geograd
