#pragma once
// MeshCNN's training augmentations, with the reference's rules, drawing from a
// geograd::Rng (so a seed fixes the variant on every platform):
//   scale_verts: each axis times N(1, 0.1) (one draw per axis, x then y then z).
//   flip_edges(p), on faces before the edge table is built: edges (numbered as
//       the edge table numbers them) are visited in a random permutation; while
//       fewer than floor(p E) are flipped, an edge flips to the other diagonal of
//       its two faces if its exact dihedral (epsilon 0, from the faces' own
//       orientation) exceeds 2.7 rad, it is interior, the new diagonal is not
//       already an edge, and both new faces have positive area. As in the
//       reference, the dihedrals are computed once before any flip. Each face
//       keeps its slot and orientation (one corner replaced), so the mesh stays
//       consistently oriented and manifold with the same edge count.
//   slide_verts(p), on a built edge mesh: vertices are visited in a random
//       permutation; while fewer than floor(p V) have moved, a vertex whose
//       incident edges all have dihedral > 2.65 moves towards the other end of
//       one random incident edge by U(0.2, 0.5) of its length. The dihedrals are
//       those of the feature mode (parity: epsilon-biased as in the reference, so
//       on unit-size meshes almost nothing moves) and are not updated as
//       vertices move, as in the reference. Vertices in no edge are skipped (the
//       reference crashes on them). Topology is unchanged.
#include <cstdint>
#include <vector>

#include "geograd/core/random.h"
#include "geograd/mesh/edge_features.h"
#include "geograd/mesh/edge_mesh.h"

namespace geograd::mesh {

inline constexpr double kFlipDihedralThreshold = 2.7;
inline constexpr double kSlideDihedralThreshold = 2.65;

// vertices: V x 3, scaled in place.
void scale_verts(std::vector<double>& vertices, Rng& rng);

// faces: F x 3 (manifold, e.g. after remove_non_manifolds), changed in place.
// Returns the number of edges flipped.
int64_t flip_edges(const std::vector<double>& vertices, std::vector<int32_t>& faces, double p, Rng& rng);
// The same with the visiting order given (a permutation of the E edge ids, in the
// edge table's numbering) instead of drawn: the reference's rules, testable
// against the reference with the same order.
int64_t flip_edges(const std::vector<double>& vertices, std::vector<int32_t>& faces, double p,
                   const std::vector<int>& order);

// Moves mesh.vertices in place; points from edge_points(mesh). Returns the number
// of vertices moved.
int64_t slide_verts(EdgeMesh& mesh, const std::vector<int32_t>& points, double p, FeatureMode mode, Rng& rng);

}  // namespace geograd::mesh
