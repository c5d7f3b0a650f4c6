#pragma once
// One mesh file -> MeshCNN's network input, the reference's from_scratch in order:
//   read (triangles only) -> remove_non_manifolds -> [scale_verts, flip_edges]
//   -> edge table -> [slide_verts] -> edge points -> 5 features (E, 5)
// Augmentation runs only when asked for and needs a generator; the reference
// augments training meshes only and caches 20 variants per mesh (variant 0
// clean) -- that policy belongs to the caller.
// Anything the reference would silently change or crash on is reported in
// `warnings`: faces dropped by remove_non_manifolds (zero area; a third face on
// an edge, named by its vertices; a duplicated or inconsistently oriented face),
// and vertices in no face. Parity features that are not finite (a
// zero-length edge) are an error naming the file, like the reference's
// "bad features".
#include <cstdint>
#include <string>
#include <vector>

#include "geograd/core/random.h"
#include "geograd/io/mesh_io.h"
#include "geograd/mesh/edge_features.h"
#include "geograd/mesh/edge_mesh.h"

namespace geograd::mesh {

struct AugmentOptions {
  bool scale_verts = false;
  double flip_edges = 0.0;   // fraction p of edges (reference scripts: 0.2 for SHREC)
  double slide_verts = 0.0;  // fraction p of vertices (reference scripts: 0.2)
  bool any() const { return scale_verts || flip_edges > 0 || slide_verts > 0; }
};

struct PrepareOptions {
  FeatureMode mode = FeatureMode::Parity;
  AugmentOptions augment;
  // Refuse (geograd::Error naming the face and edge) instead of dropping the
  // faces remove_non_manifolds would drop. Off by default: dropping is the
  // reference's behaviour, and its label files were made after it.
  bool strict_manifold = false;
};

struct PreparedMesh {
  EdgeMesh mesh;
  std::vector<int32_t> edge_points;  // E x 4
  std::vector<double> features;      // E x 5, channels-last
  int64_t dropped_zero_area = 0;
  int64_t dropped_reused_half_edge = 0;
  int64_t isolated_vertices = 0;
  int64_t flipped_edges = 0;
  int64_t slid_vertices = 0;
  std::vector<std::string> warnings;
  int64_t num_edges() const { return mesh.num_edges(); }
};

// `rng` may be null only when options.augment is empty.
PreparedMesh prepare_mesh(io::TriangleSoup soup, const PrepareOptions& options = {}, Rng* rng = nullptr);
PreparedMesh prepare_mesh(const std::string& path, const PrepareOptions& options = {}, Rng* rng = nullptr);

}  // namespace geograd::mesh
