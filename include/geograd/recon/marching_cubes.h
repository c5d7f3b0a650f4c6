#pragma once
// Marching cubes: the triangle mesh of a level set of a scalar field sampled on a
// regular grid (Lorensen and Cline 1987), made manifold and watertight.
//
// Topology. A cube's corners are inside (value < level) or outside. Where the
// level set crosses a cube face it leaves segments between the crossed edges; a
// face with its two inside corners diagonally opposite is ambiguous, and the
// asymptotic decider (Nielson and Hamann 1991) settles it: the inside corners are
// joined across the face when the bilinear interpolant's saddle is inside, which
// for corner values a, c inside and b, d outside (relative to the level) is
// (a c > b d). Both cubes sharing a face compute the same two products from the
// same four values, so they cut the face alike and the mesh has no cracks. The
// segments of a cube's six faces close into loops on its surface; each loop
// becomes one disc: a triangle (3 corners), two triangles across the shorter
// interior diagonal (4 corners), or a fan around one extra vertex at the loop's
// centroid moved onto the trilinear interpolant's level set (more corners, or 4
// whose diagonals both lie in a cube face). The cube-interior ambiguity (where
// Marching Cubes 33 may join two loops by a tunnel) is always resolved as separate
// discs. The loops of every sign pattern and face decision (256 x 64) are
// generated once, from these rules, into a table.
//
// What that guarantees: every mesh edge on a cube face is shared by the two cubes
// beside the face, one triangle each, and every other edge lies inside one cube
// between two of its triangles; so where the level set stays inside the grid the
// mesh is closed, edge- and vertex-manifold and consistently oriented, and its
// Euler characteristic is the level set's. Where it meets the grid's border the
// mesh has boundary edges there.
//
// Geometry. A crossed edge's vertex is at t = (level - v0) / (v1 - v0) along it;
// vertices are shared through their grid edge (one per crossed edge, welded), so
// the output is an indexed mesh. Faces wind counter-clockwise seen from the
// outside (value > level): normals point towards increasing values, outwards for
// a signed distance field. A value exactly at the level counts as outside; it puts
// the vertex on a grid point, where several vertices may coincide (zero-area faces).
#include <array>
#include <cstdint>
#include <vector>

namespace geograd::recon {

// Values on nx * ny * nz grid points, x fastest: value(x, y, z) = values[x + nx (y + ny z)],
// at position origin + spacing * (x, y, z).
struct ScalarGrid {
  std::array<int64_t, 3> size{0, 0, 0};  // each >= 2
  std::array<double, 3> origin{0, 0, 0};
  std::array<double, 3> spacing{1, 1, 1};  // each > 0
  std::vector<float> values;
};

struct IsoSurface {
  std::vector<double> vertices;  // V x 3
  std::vector<int32_t> faces;    // F x 3

  int64_t num_vertices() const { return static_cast<int64_t>(vertices.size() / 3); }
  int64_t num_faces() const { return static_cast<int64_t>(faces.size() / 3); }
};

// Errors (geograd::Error): a size under 2, a values count that does not match, a
// non-positive spacing, a NaN value (named by its grid point), a non-finite level.
IsoSurface marching_cubes(const ScalarGrid& grid, double level);

}  // namespace geograd::recon
