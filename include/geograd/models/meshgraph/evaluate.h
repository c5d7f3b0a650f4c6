#pragma once
// Running the vertex segmenter on meshes, and its metrics (per mesh, then the
// mean over meshes, as MeshCNN's):
//   face accuracy    hard, per face: predicted label (the argmax of the mean of its
//                    three vertices' class probabilities) == its true label (data.h)
//   vertex accuracy  over the vertices that have a label
#include <cstdint>
#include <vector>

#include "geograd/models/file_score.h"
#include "geograd/models/meshgraph/data.h"
#include "geograd/models/meshgraph/network.h"

namespace geograd::models::meshgraph {

// Softmax probabilities (V x num_classes, row-major) of every mesh, in eval mode
// without a graph, batch_size meshes at a time.
std::vector<std::vector<float>> predict(VertexSegmenter& net, const std::vector<const MeshGraphExample*>& examples,
                                        int batch_size);

// Per-face labels from per-vertex probabilities (V x C) and triangles (F x 3).
std::vector<int32_t> face_predictions(const std::vector<float>& vertex_probs, int num_classes,
                                      const std::vector<int32_t>& faces);

struct MeshGraphEvalResult {
  int64_t meshes = 0;
  double face_accuracy = 0, vertex_accuracy = 0;
  std::vector<FileScore> files;  // per mesh: accuracy = its face accuracy
};
MeshGraphEvalResult evaluate(VertexSegmenter& net, const std::vector<MeshGraphExample>& examples, int batch_size);

}  // namespace geograd::models::meshgraph
