#pragma once
// The connectivity MeshPool collapses and MeshUnpool restores: one mesh's edge
// rows in EdgeMesh's layout (edges E x 2, gemm E x 4, sides E x 4) plus what
// collapsing needs and EdgeMesh does not keep: the vertex -> incident edge lists
// (`ve`, as the reference keeps them), vertex positions and which vertices are
// still alive. Edge rows are compacted after every pooling level (the reference's
// mesh.clean); vertex ids never are (a dead vertex keeps its id, marked dead).
//
// Topologies are values: mesh_pool() returns new ones and never touches its
// input, so a batch's level-0 topologies can be built once per mesh and reused
// every epoch (the reference mutates its meshes and reloads them per batch).
#include <cstdint>
#include <string>
#include <vector>

#include "geograd/mesh/edge_mesh.h"
#include "geograd/tensor/tensor.h"

namespace geograd::mesh {

struct MeshTopology {
  std::string source;                    // the mesh's file, for error messages
  std::vector<int32_t> edges;            // E x 2 vertex ids; edges[e][0] survives a collapse of e
  std::vector<int32_t> gemm;             // E x 4 neighbours (a, b, c, d), -1 at a boundary
  std::vector<int32_t> sides;            // E x 4: gemm[gemm[e][k]][sides[e][k]] == e
  std::vector<std::vector<int32_t>> ve;  // V: edges at each vertex (PoolMode::parity may keep stale ids)
  std::vector<double> vertices;          // V x 3; a collapse moves the survivor to the midpoint
  std::vector<uint8_t> vertex_alive;     // V

  int64_t num_edges() const { return static_cast<int64_t>(edges.size() / 2); }
  int64_t num_vertices() const { return static_cast<int64_t>(vertex_alive.size()); }  // dead ones included
};

// Copies the mesh's arrays; ve lists every vertex's edges in ascending id order.
// Throws geograd::Error naming mesh.source if the arrays' sizes disagree.
MeshTopology make_topology(const EdgeMesh& mesh);

// The batch's neighbour tables as one int32 tensor (B, rows, 4), the layout
// mesh_conv reads; rows past a mesh's edge count are all -1. rows must be at
// least every mesh's edge count.
Tensor gemm_table(const std::vector<MeshTopology>& batch, int64_t rows);

// The triangles gemm describes, each once, as F x 3 vertex ids oriented like the
// mesh they came from (slots 0, 1 of a row are the next and next-next edges of
// its first face in that face's order, and pooling keeps it so).
std::vector<int32_t> topology_faces(const MeshTopology& t);

// Empty when t is a consistent manifold edge table, else a sentence naming the
// first broken rule and the edge or vertex: neighbours in range and symmetric
// through sides, each slot pair a triangle whose other two edges list it back,
// the two faces of an edge distinct and consistently oriented (slots 0 and 2
// touch opposite ends of the edge, as for any mesh the reference's
// remove_non_manifolds kept), no vertex pair used by two edges, and every edge in
// the ve lists of both its endpoints.
std::string check_topology(const MeshTopology& t);

// Vertices whose faces form more than one fan (two cones meeting at a point).
// The reference's preparation lets them through (a few human_seg and COSEG
// meshes have one). Pooling never creates one on a closed manifold mesh; on an
// open one the reference's rules (PoolMode::parity) may merge two boundary
// vertices into one, which PoolMode::exact refuses. t must pass check_topology.
int64_t pinched_vertices(const MeshTopology& t);

// V - E + F over the vertices edges use (2 for a closed sphere-like mesh).
int64_t euler_characteristic(const MeshTopology& t);

}  // namespace geograd::mesh
