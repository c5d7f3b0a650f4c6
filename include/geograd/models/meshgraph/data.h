#pragma once
// Meshes as vertex graphs for the vertex segmenter, and how MeshCNN's per-edge
// labels (seg/*.eseg, human_seg's format) become per-vertex training targets and
// per-face test labels:
//   faces      the mesh as MeshCNN reads it (mesh::prepare_mesh: zero-area and
//              non-manifold faces dropped, with warnings), so the .eseg edge order
//              holds
//   vertex     the most common label among the vertex's edges (ties to the smallest
//              label); a vertex on no edge has none (-1, ignored by the loss)
//   face       the most common label of its three edges, ties to the smallest
//              (MeshCNN's face_truth, the hard per-face metric MeshCNN, DiffusionNet
//              and the point families here report)
// Features per vertex: xyz centred and scaled into the unit sphere
// (points::fit_unit_sphere) and the unit area-weighted normal (0 on a vertex in no
// face). A face's predicted label is the argmax of its three vertices' mean class
// probabilities (models/meshgraph/evaluate.h).
#include <cstdint>
#include <string>
#include <vector>

#include "geograd/core/random.h"
#include "geograd/graph/csr.h"
#include "geograd/mesh/edge_mesh.h"
#include "geograd/models/dataset.h"
#include "geograd/models/meshgraph/network.h"

namespace geograd::models::meshgraph {

struct MeshGraphExample {
  std::string name, path;
  std::vector<double> vertices;  // V x 3, as read (segment's output frame)
  std::vector<int32_t> faces;    // F x 3, the faces kept
  std::vector<float> xyz;        // V x 3, in the unit sphere
  std::vector<float> normals;    // V x 3
  graph::CsrGraph op;            // block_operator() of the vertex graph of `faces`
  std::vector<int32_t> vertex_labels;  // V (-1: none); empty without labels
  std::vector<int32_t> face_labels;    // F; empty without labels
  std::vector<std::string> warnings;   // what reading the mesh repaired
  int64_t num_vertices() const { return static_cast<int64_t>(xyz.size() / 3); }
};

// Per-vertex labels from per-edge labels (the rule above). edges: E x 2 vertex ids.
std::vector<int32_t> vertex_labels_from_edges(int64_t num_vertices, const std::vector<int32_t>& edges,
                                              const std::vector<int32_t>& edge_labels, int num_classes);
// Unit area-weighted vertex normals (V x 3) of triangles F x 3.
std::vector<float> vertex_normals(const std::vector<double>& vertices, const std::vector<int32_t>& faces);

// A mesh file without labels (segment).
MeshGraphExample load_mesh_graph(const std::string& path, const MeshGraphConfig& config);
// A segmentation sample of a MeshCNN-layout listing, labels minus the listing's offset.
MeshGraphExample load_labelled_mesh_graph(const Sample& sample, const Dataset& listing, const MeshGraphConfig& config);
// Every sample of a listing (in parallel; the first failing file's error is thrown).
std::vector<MeshGraphExample> load_graph_split(const Dataset& listing, const MeshGraphConfig& config);

// Examples as one batch; with `rotate`, each mesh's xyz and normals turned by its
// own draw of the rotation (rng seeded from (seed, epoch, example id)).
struct GraphBatch {
  GraphInput input;
  Tensor targets;  // (N) int32 vertex labels (-1: none), or undefined without labels
};
GraphBatch make_graph_batch(const std::vector<const MeshGraphExample*>& examples,
                            pointcloud::Rotation rotate = pointcloud::Rotation::None, uint64_t seed = 0,
                            int epoch = 0, const std::vector<int64_t>& example_ids = {});

}  // namespace geograd::models::meshgraph
