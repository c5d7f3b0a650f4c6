#pragma once
// The cube cases of recon/marching_cubes.h, generated from its rules: for each
// sign pattern of the 8 corners and each decision on its ambiguous faces, the
// loops the level set draws on the cube's surface, as cycles of crossed edges.
//
// Corner c sits at offset (c & 1, c >> 1 & 1, c >> 2 & 1) in the cube; bit c of a
// sign pattern is set when corner c is inside. Edge e joins corners
// cube_edges()[e].from and .to along .axis (from has that axis' bit clear). Face f
// is the side (axis, side) with its corners in cyclic order. Bit f of a face
// decision is set when face f's inside corners are joined across it; only the
// bits of ambiguous faces are read (the others must be 0).
#include <array>
#include <cstdint>

namespace geograd::recon::mc {

struct CubeEdge {
  int8_t from, to, axis;
};
struct CubeFace {
  std::array<int8_t, 4> corners;  // cyclic
  int8_t axis, side;
};
const std::array<CubeEdge, 12>& cube_edges();
const std::array<CubeFace, 6>& cube_faces();

// One loop: edges[begin .. begin + size) of its case, in order, such that the
// loop's triangles (a fan in that order) face the outside. split[0] (split[1]):
// for a 4-edge loop, whether its diagonal between loop positions 0 and 2 (1 and 3)
// runs through the cube's interior, so no other cube can hold the same edge.
struct Loop {
  uint8_t begin = 0, size = 0;
  std::array<bool, 2> split{false, false};
};

struct CubeCase {
  uint8_t num_loops = 0;
  std::array<uint8_t, 12> edges{};
  std::array<Loop, 4> loops{};
};

// Bit f set when face f is ambiguous under `signs`.
uint8_t ambiguous_faces(int signs);
// signs in [0, 256), face_bits in [0, 64) with only ambiguous faces' bits set.
const CubeCase& cube_case(int signs, int face_bits);

}  // namespace geograd::recon::mc
