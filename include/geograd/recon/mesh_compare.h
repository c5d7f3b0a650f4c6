#pragma once
// How far apart two triangle meshes are, from points sampled on their surfaces,
// and what each is like (recon/mesh_quality.h).
//
// `samples` points are drawn area-uniformly on each surface (faces of zero area
// are never drawn; points::sample_surface with the seed, and seed + 1 for B).
// d_ab are the distances from A's samples to B's surface (exact point-to-triangle
// distances through an AABB tree), d_ba the other way. Then
//   chamfer_l1          (mean d_ab + mean d_ba) / 2
//   chamfer_l2          (mean d_ab^2 + mean d_ba^2) / 2
//   hausdorff           max(max d_ab, max d_ba): the symmetric Hausdorff distance
//                       of the samples, a lower bound of the surfaces' own
//   normal_consistency  the mean over both directions of |n_s . n_c|, n_s the
//                       normal of the face a sample lies on, n_c that of the
//                       closest face of the other surface (1: parallel everywhere;
//                       unsigned, so flipped orientation does not count)
//   precision           share of B's samples within `threshold` of A
//   recall              share of A's samples within `threshold` of B
//   fscore              2 P R / (P + R) (0 when both are 0)
// threshold defaults to 1% of the diagonal of A's bounding box. And how well each
// mesh's edges follow A's principal curvature directions
// (recon/curvature_alignment.h; A's curvatures by jet fitting).
#include <cstdint>

#include "geograd/io/mesh_io.h"
#include "geograd/recon/curvature_alignment.h"
#include "geograd/recon/mesh_quality.h"

namespace geograd::recon {

struct CompareOptions {
  int64_t samples = 100000;  // per surface
  double threshold = 0;      // F-score distance; 0: 1% of A's bounding-box diagonal
  uint64_t seed = 0;
};

struct MeshComparison {
  double chamfer_l1 = 0;
  double chamfer_l2 = 0;
  double hausdorff = 0;
  double normal_consistency = 0;
  double precision = 0;
  double recall = 0;
  double fscore = 0;
  double threshold = 0;  // the one used
  int64_t samples = 0;   // per surface
  MeshQuality a, b;
  CurvatureAlignment alignment_a, alignment_b;  // each against A's directions
};

// Errors (naming the mesh's source): a mesh without a face of non-zero area,
// samples below 1, a negative or non-finite threshold, and mesh_quality's.
MeshComparison compare_meshes(const io::TriangleSoup& a, const io::TriangleSoup& b, const CompareOptions& options = {});

}  // namespace geograd::recon
