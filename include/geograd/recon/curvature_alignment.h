#pragma once
// How well a mesh's edges follow a reference surface's principal curvature
// directions: Differentiable Surface Triangulation's alignment measure, and the
// same as an angle.
//
// For each vertex of `mesh`, the reference's maximum-curvature direction d1 is
// read at the reference vertex nearest to it on its closest reference face (an
// AABB tree; directions are lines, so none is interpolated). Over the unit edges e
// leaving the vertex:
//   measure  1/2 [max_e (e . d1) + max_e (-e . d1)]: 1 when an edge runs along d1
//            each way (the method's measure); a regular fan of six edges at a random
//            turn scores about 0.955
//   angle    the smallest angle between an edge and the line of d1, in degrees
//            (0 aligned, about 15 for that random fan)
// averaged over the vertices whose reference direction means something: those
// where the reference's anisotropy |k1 - k2| / (|k1| + |k2|) is at least 1/2 (on a
// sphere or a plane there is no direction to follow).
#include <cstdint>

#include "geograd/io/mesh_io.h"
#include "geograd/recon/curvature.h"

namespace geograd::recon {

struct CurvatureAlignment {
  double measure = 0;
  double angle_deg = 0;
  int64_t vertices = 0;  // the vertices averaged over (0: the values are 0)
};

// Errors: reference_curvatures of another vertex count, a reference without a face
// of non-zero area.
CurvatureAlignment curvature_alignment(const io::TriangleSoup& mesh, const io::TriangleSoup& reference,
                                       const PrincipalCurvatures& reference_curvatures);

}  // namespace geograd::recon
