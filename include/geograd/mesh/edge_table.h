#pragma once
// MeshCNN's edge table, built exactly as the reference's mesh_prepare.py does
// (its edge ids and neighbour slots are part of the .eseg label format):
//   remove_non_manifolds: walk faces in order; drop a face whose area is exactly
//       zero, or one of whose directed half-edges (v_i -> v_{i+1}) an earlier
//       kept face already has (duplicated, inconsistently oriented or extra
//       faces on an edge). The reference means to drop zero-area faces but
//       asserts first; we drop them, so such meshes load (the caller warns).
//   build_edge_mesh: edges numbered by first appearance over the faces, each
//       face (v0, v1, v2) visiting (v0v1), (v1v2), (v2v0), keyed by sorted ids;
//       gemm slots 0, 1 = next and next-next edge of the first face holding e,
//       slots 2, 3 those of the second face, -1 at a boundary; sides[e][k] =
//       slot of e in gemm[gemm[e][k]]; edge_areas[e] = sum over its faces of
//       area / 3, over the total area.
//   edge_points: E x 4 vertex ids (v0, v1, v2, v3): v0 the endpoint of e shared
//       with gemm[e][0], v1 the other, v2 / v3 the apexes of the first / second
//       face; at a boundary the missing side repeats the existing one.
// After remove_non_manifolds no edge can have more than two faces (each
// direction of an edge survives in at most one face); build_edge_mesh still
// checks, for callers that pass faces of their own.
#include <cstdint>
#include <string>
#include <vector>

#include "geograd/mesh/edge_mesh.h"

namespace geograd::mesh {

// A face remove_non_manifolds dropped because its directed edge from -> to was
// taken. If to -> from was taken too, the edge already had two faces and this
// would have been a third (a non-manifold edge); otherwise the face duplicates
// an earlier one or is oriented against its neighbour.
struct DroppedFace {
  int64_t face = 0;  // input face id
  int32_t from = 0, to = 0;
  bool third_face = false;
};

struct FaceFilter {
  std::vector<int32_t> faces;              // F' x 3, the kept faces in order
  std::vector<int64_t> dropped_zero_area;  // input face ids
  std::vector<DroppedFace> dropped_reused_half_edge;
};

// vertices: V x 3; faces: F x 3.
FaceFilter remove_non_manifolds(const std::vector<double>& vertices, const std::vector<int32_t>& faces);

// Fills edges, gemm, sides and edge_areas from `faces` (already filtered). Throws
// geograd::Error naming `source` and the edge's vertices if an edge has a third face.
EdgeMesh build_edge_mesh(std::string source, std::vector<double> vertices, std::vector<int32_t> faces);

// E x 4, see above.
std::vector<int32_t> edge_points(const EdgeMesh& mesh);

// The edges at each vertex, ascending (the reference's `ve` lists): vertex v has
// edges[offsets[v] .. offsets[v + 1]).
struct VertexEdges {
  std::vector<int32_t> offsets;  // V + 1
  std::vector<int32_t> edges;    // 2E
};
VertexEdges vertex_edges(const EdgeMesh& mesh);

// Area of triangle (a, b, c) the reference's way: |(b - a) x (c - b)| / 2.
double triangle_area(const double* a, const double* b, const double* c);

}  // namespace geograd::mesh
