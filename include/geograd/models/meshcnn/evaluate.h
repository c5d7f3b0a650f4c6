#pragma once
// Running a MeshCNN network on prepared meshes, and the reference's metrics.
//   classification: accuracy = correct meshes / meshes.
//   segmentation (per mesh, then averaged over meshes):
//     soft accuracy   the reference's: an edge is right when its predicted class
//                     has a non-zero soft label; edges weighted by edge_areas
//     edge accuracy   hard: predicted class == the .eseg label, unweighted
//     face accuracy   hard, per face: a face's true label is the most common .eseg
//                     label of its three edges (ties to the smallest label); its
//                     prediction is the argmax of its three edges' summed class
//                     probabilities
#include <cstdint>
#include <vector>

#include "geograd/models/file_score.h"
#include "geograd/models/meshcnn/data.h"
#include "geograd/models/meshcnn/networks.h"

namespace geograd::models::meshcnn {

// Softmax probabilities, in eval mode without a graph, batch by batch:
// classification (N, nclasses); segmentation (N, ninput_edges, nclasses).
Tensor predict(MeshNetwork& net, const std::vector<const MeshInput*>& inputs, int batch_size);

// Per-face labels from per-edge probabilities (E x C, row-major) and face_edges (F x 3).
std::vector<int32_t> face_predictions(const float* edge_probs, int64_t nclasses, const std::vector<int32_t>& face_edges);
std::vector<int32_t> face_truth(const std::vector<int32_t>& edge_labels, const std::vector<int32_t>& face_edges);

struct EvalResult {
  int64_t meshes = 0;
  double accuracy = 0;  // classification accuracy, or the soft edge accuracy
  // segmentation only:
  double soft_accuracy = 0, edge_accuracy = 0, face_accuracy = 0;
  bool has_soft = false;  // false when the split has no soft labels: accuracy is then edge_accuracy
  // One per mesh, in split order; a segmentation's accuracy is its soft (or, without
  // soft labels, hard edge) accuracy: the split's metrics are their means.
  std::vector<FileScore> files;
};

EvalResult evaluate(MeshNetwork& net, const MeshSplit& split, int batch_size);

}  // namespace geograd::models::meshcnn
