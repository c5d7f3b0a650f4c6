// The MeshCNN preparation pipeline for one mesh (order in meshcnn_prepare.h).
#include "geograd/mesh/meshcnn_prepare.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "geograd/core/error.h"
#include "geograd/mesh/augment.h"
#include "geograd/mesh/edge_table.h"

namespace geograd::mesh {

namespace {

// "3 faces (0-based ids 4, 9, 17)", listing at most a few ids.
std::string face_list(const std::vector<int64_t>& ids) {
  std::ostringstream s;
  s << ids.size() << (ids.size() == 1 ? " face" : " faces") << " (0-based id" << (ids.size() == 1 ? " " : "s ");
  const size_t shown = std::min<size_t>(ids.size(), 5);
  for (size_t i = 0; i < shown; ++i) s << (i ? ", " : "") << ids[i];
  s << (ids.size() > shown ? ", ...)" : ")");
  return s.str();
}

int64_t count_isolated(const EdgeMesh& m) {
  std::vector<char> used(static_cast<size_t>(m.num_vertices()), 0);
  for (int32_t v : m.edges) used[v] = 1;
  int64_t n = 0;
  for (char u : used) n += !u;
  return n;
}

// Warnings (or, when strict, an error) for the faces remove_non_manifolds dropped.
void report_dropped(const FaceFilter& kept, const std::string& src, bool strict, std::vector<std::string>& warnings) {
  using ::geograd::detail::concat;
  const char* const strict_hint =
      " (strict_manifold is on: fix the mesh, or turn it off to drop the face as the reference does)";
  if (!kept.dropped_zero_area.empty()) {
    GEOGRAD_CHECK(!strict, src, ": face ", kept.dropped_zero_area[0], " has zero area", strict_hint);
    warnings.push_back(concat(src, ": dropped ", face_list(kept.dropped_zero_area),
                              " with zero area (the reference stops on these with 'has zero area face')"));
  }
  for (bool third : {true, false}) {
    std::vector<int64_t> ids;
    const DroppedFace* first = nullptr;
    for (const DroppedFace& d : kept.dropped_reused_half_edge) {
      if (d.third_face != third) continue;
      ids.push_back(d.face);
      if (!first) first = &d;
    }
    if (!first) continue;
    const std::string what =
        third ? concat("would be a third face on the edge between vertices ", first->from, " and ", first->to)
              : concat("repeats the directed edge ", first->from, "->", first->to,
                       " of an earlier face (duplicated, or oriented against its neighbour)");
    GEOGRAD_CHECK(!strict, src, ": face ", first->face, " ", what, strict_hint);
    warnings.push_back(concat(src, ": dropped ", face_list(ids),
                              third ? " that would be third faces on an edge" : " repeating a directed edge",
                              " (first: face ", first->face, " ", what, "), as the reference does"));
  }
}

}  // namespace

PreparedMesh prepare_mesh(io::TriangleSoup soup, const PrepareOptions& options, Rng* rng) {
  GEOGRAD_CHECK(rng || !options.augment.any(), soup.source, ": augmentation needs a random generator");
  PreparedMesh out;
  out.warnings = std::move(soup.warnings);
  FaceFilter kept = remove_non_manifolds(soup.vertices, soup.faces);
  out.dropped_zero_area = static_cast<int64_t>(kept.dropped_zero_area.size());
  out.dropped_reused_half_edge = static_cast<int64_t>(kept.dropped_reused_half_edge.size());
  report_dropped(kept, soup.source, options.strict_manifold, out.warnings);
  GEOGRAD_CHECK(!kept.faces.empty(), soup.source, ": no faces left after removing degenerate and non-manifold faces");

  const AugmentOptions& aug = options.augment;
  if (aug.scale_verts) scale_verts(soup.vertices, *rng);
  if (aug.flip_edges > 0) out.flipped_edges = flip_edges(soup.vertices, kept.faces, aug.flip_edges, *rng);
  out.mesh = build_edge_mesh(std::move(soup.source), std::move(soup.vertices), std::move(kept.faces));
  out.edge_points = edge_points(out.mesh);
  if (aug.slide_verts > 0) out.slid_vertices = slide_verts(out.mesh, out.edge_points, aug.slide_verts, options.mode, *rng);

  out.isolated_vertices = count_isolated(out.mesh);
  if (out.isolated_vertices > 0) {
    out.warnings.push_back(out.mesh.source + ": " + std::to_string(out.isolated_vertices) +
                           (out.isolated_vertices == 1 ? " vertex is" : " vertices are") +
                           " in no kept face (kept, and ignored)");
  }
  out.features = edge_angles_and_ratios(out.mesh, out.edge_points, options.mode);
  for (size_t i = 0; i < out.features.size(); ++i) {
    GEOGRAD_CHECK(std::isfinite(out.features[i]), out.mesh.source, ": edge ", i / kEdgeFeatureChannels,
                  " has a non-finite feature (zero-length edge?)");
  }
  return out;
}

PreparedMesh prepare_mesh(const std::string& path, const PrepareOptions& options, Rng* rng) {
  return prepare_mesh(io::read_mesh(path), options, rng);
}

}  // namespace geograd::mesh
