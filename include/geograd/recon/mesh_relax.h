#pragma once
// A clean-up pass over a remeshed surface, the local operations CGAL's isotropic
// remeshing is made of, without splits: in each round, edges shorter than
// collapse_below target edges are collapsed (shortest first), edges between nearly
// coplanar faces are flipped where that improves the two faces' angles, and
// vertices are relaxed tangentially (each towards the area-weighted centroid of its
// faces, within its tangent plane) and projected back onto a reference surface.
// dsr (recon/remesh.h) ends with it.
//
// Vertices on the mesh's boundary or on a feature edge (faces turning by more than
// feature_deg) do not move (a collapse keeps such an end where it is). A flip or
// a move is kept only when it leaves fewer corner angles outside [30, 90] degrees
// without a new sliver (a smallest angle below both its old value and 20
// degrees), or as many with a larger smallest angle (over the faces it changes);
// a collapse when it leaves no more such angles and no new sliver, and the two
// ends share exactly the two neighbours across the edge. None may turn a face by
// more than 30 degrees: the mesh
// stays manifold, oriented, closed where it was, and on the reference surface.
#include <cstdint>
#include <vector>

#include "geograd/io/mesh_io.h"

namespace geograd::recon {

struct MeshRelaxOptions {
  int rounds = 3;               // of collapses, flips and relaxation (then a last round of flips)
  double flat_deg = 30;         // an edge flips only when its faces, before and after, turn by less
  double feature_deg = 60;      // vertices on edges whose faces turn by more do not move
  double target_edge = 0;       // > 0: collapse edges shorter than collapse_below of it, unless
  double collapse_below = 0.8;  // that makes one longer than collapse_longest of it (CGAL's 4/5
  double collapse_longest = 4.0 / 3;  // and 4/3); 0: no collapses
  int64_t min_vertices = 0;     // collapses stop when the faces use this many vertices
  bool keep_directions = false; // collapses only: no flips, no relaxation (both turn edges away
                                // from directions an optimisation aligned them with)
};

struct MeshRelaxStats {
  int64_t collapses = 0;
  int64_t flips = 0;
  int64_t moves = 0;  // vertex moves kept, over all rounds
};

// vertices V x 3 and faces F x 3 (a manifold, consistently oriented mesh) are
// changed in place; a collapse leaves its vertex unused (in no face), at its place.
// The surface is what moved vertices are projected onto (it needs a face of
// non-zero area). Errors: coordinates or corners not in triples, a face vertex out
// of range.
MeshRelaxStats relax_mesh(std::vector<double>& vertices, std::vector<int32_t>& faces, const io::TriangleSoup& surface,
                          const MeshRelaxOptions& options = {});

}  // namespace geograd::recon
