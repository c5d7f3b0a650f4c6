#pragma once
// A triangle mesh as MeshCNN sees it, in flat arrays (built once per mesh from
// OpenMesh or the file reader; hot loops never touch OpenMesh handles).
//   edges:  E x 2 vertex ids, numbered by first appearance over the faces in file
//           order, each face (v0, v1, v2) visiting (v0v1), (v1v2), (v2v0)
//   gemm:   E x 4 neighbour slots (a, b, c, d): a, b the next edges of the first
//           face holding e (in that face's order), c, d those of the second; -1 at
//           a boundary
//   sides:  E x 4, the slot of e in the row of gemm[e][k]: gemm[gemm[e][k]][sides[e][k]] == e
// These orders are part of the data format: .eseg label files depend on them.
#include <cstdint>
#include <string>
#include <vector>

namespace geograd::mesh {

struct EdgeMesh {
  std::string source;              // file it came from, for error messages
  std::vector<double> vertices;    // V x 3
  std::vector<int32_t> faces;      // F x 3, after the reference's non-manifold face removal
  std::vector<int32_t> edges;      // E x 2
  std::vector<int32_t> gemm;       // E x 4
  std::vector<int32_t> sides;      // E x 4
  std::vector<double> edge_areas;  // E: sum over incident faces of area / 3, over the total area

  int64_t num_vertices() const { return static_cast<int64_t>(vertices.size() / 3); }
  int64_t num_faces() const { return static_cast<int64_t>(faces.size() / 3); }
  int64_t num_edges() const { return static_cast<int64_t>(edges.size() / 2); }
};

}  // namespace geograd::mesh
