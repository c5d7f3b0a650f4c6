#pragma once
// Uniform random points on a triangle mesh's surface: a face is drawn with
// probability proportional to its area (binary search in the cumulative areas),
// then a point uniform in it by the square-root trick
//   p = (1 - sqrt(r1)) a + sqrt(r1) (1 - r2) b + sqrt(r1) r2 c.
// Deterministic for a seed (geograd's own Rng). Each point carries its face (so
// face labels can be carried to points) and that face's unit normal.
#include <cstdint>
#include <vector>

namespace geograd::points {

struct SurfaceSample {
  std::vector<float> points;   // n x 3
  std::vector<float> normals;  // n x 3, the unit normal of the face each point lies on
  std::vector<int32_t> face;   // n, the face index of each point
};

// vertices V x 3, faces F x 3 (0-based). Errors: no faces, an index out of
// range, non-finite vertices, zero total area, n < 1.
SurfaceSample sample_surface(const std::vector<double>& vertices, const std::vector<int32_t>& faces, int64_t n,
                             uint64_t seed);

}  // namespace geograd::points
