#pragma once
// Mesh files (OBJ, OFF, PLY, STL) into plain arrays, in exact file order.
//   read_polygons: vertices V x 3 (double) and faces of any corner count (CSR),
//                  0-based; every index and coordinate checked
//   read_mesh:     the same as triangles F x 3 (int32) -- what MeshCNN consumes
//   inspect_mesh:  counts for `geograd info` (edges, boundary, non-manifold, ...)
// The readers are our own, not OpenMesh's: OpenMesh's TriMesh silently drops
// "complex" faces and renumbers, and MeshCNN's edge numbering (so its .eseg label
// files) depends on the exact face order in the file.
//
// Format rules (as MeshCNN's loader where it has one):
//   OBJ: only `v` and `f` lines count; `f` corners may be `i`, `i/t`, `i//n`,
//        `i/t/n`; negative indices count back from the vertices read so far;
//        positive indices may point forward (checked at the end of the file).
//   OFF: `OFF`, `COFF`, `NOFF`, `CNOFF` (extra per-vertex values ignored);
//        one vertex or face per line; binary OFF and other dimensions refused.
//   PLY: ascii, binary_little_endian, binary_big_endian; `vertex` x/y/z and the
//        `face` list `vertex_indices` (or `vertex_index`); other data skipped.
//   STL: ascii or binary (told apart by the binary size rule 84 + 50 n);
//        corners are merged into vertices by exact coordinates, first
//        appearance first.
// Text files may start with a UTF-8 byte-order mark.
// Every problem is a geograd::IoError naming the file (and line or element)
// and what is wrong: missing, empty or non-regular file (a FIFO, a device), no
// faces, a face with fewer than 3 corners, an index out of range, a NaN/inf
// coordinate, a truncated file, OFF or PLY data beyond the counts its header
// declares, or counts too large for the file's size.
//
// Faces with more than 3 corners: MeshCNN requires triangles, so read_mesh
// refuses them by default (naming the first such face). With
// PolygonPolicy::FanTriangulate, a k-gon (c0..c{k-1}) becomes the triangles
// (c0, c{i}, c{i+1}) and a warning is recorded in TriangleSoup::warnings.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace geograd::io {

struct PolygonSoup {
  std::string source;                 // the path read, for messages
  std::vector<double> vertices;       // V x 3
  std::vector<int64_t> face_offsets;  // F + 1: face f is indices[offsets[f], offsets[f+1])
  std::vector<int32_t> face_indices;  // 0-based vertex ids

  int64_t num_vertices() const { return static_cast<int64_t>(vertices.size() / 3); }
  int64_t num_faces() const { return static_cast<int64_t>(face_offsets.size()) - 1; }
  int64_t corners(int64_t f) const { return face_offsets[f + 1] - face_offsets[f]; }
};

struct TriangleSoup {
  std::string source;
  std::vector<double> vertices;       // V x 3
  std::vector<int32_t> faces;         // F x 3, 0-based, in file order
  std::vector<std::string> warnings;  // e.g. polygons split into triangles

  int64_t num_vertices() const { return static_cast<int64_t>(vertices.size() / 3); }
  int64_t num_faces() const { return static_cast<int64_t>(faces.size() / 3); }
};

enum class PolygonPolicy { Reject, FanTriangulate };

struct MeshReadOptions {
  PolygonPolicy polygons = PolygonPolicy::Reject;
};

// The extension with its dot, lower-cased: ".obj" for "a/B.OBJ" ("" without one).
std::string lower_extension(const std::string& path);
// True for the extensions the readers know: .obj .off .ply .stl, any case.
bool is_mesh_file(const std::string& path);

// Format chosen by the extension. Throws IoError.
PolygonSoup read_polygons(const std::string& path);
// read_polygons on bytes already in memory: `name` stands for the file (its
// extension picks the format, messages start with it).
PolygonSoup parse_polygons(std::string_view bytes, const std::string& name);
TriangleSoup read_mesh(const std::string& path, const MeshReadOptions& options = {});
// The second half of read_mesh, for callers that already hold polygons.
TriangleSoup triangulate(PolygonSoup soup, PolygonPolicy policy);

// What `geograd info` prints about a mesh file. Edges are the undirected sides of
// the faces as written (polygons are not triangulated for these counts).
struct MeshStats {
  int64_t vertices = 0;
  int64_t faces = 0;
  int64_t polygon_faces = 0;      // faces with more than 3 corners
  int64_t edges = 0;
  int64_t boundary_edges = 0;     // in exactly one face
  int64_t non_manifold_edges = 0; // in more than two faces
  int64_t components = 0;         // faces linked through shared vertices; isolated vertices excluded
  int64_t isolated_vertices = 0;  // in no face
  int64_t degenerate_faces = 0;   // zero area (repeated corner or collinear corners)
  double bbox_min[3] = {0, 0, 0};
  double bbox_max[3] = {0, 0, 0};
  bool closed_manifold() const { return boundary_edges == 0 && non_manifold_edges == 0; }
};

MeshStats inspect_mesh(const std::string& path);
MeshStats mesh_stats(const PolygonSoup& soup);

}  // namespace geograd::io
