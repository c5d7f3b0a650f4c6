#pragma once
// Running DiffusionNet on meshes, and the references' metrics:
//   classification  accuracy: correct meshes / meshes
//   segmentation    face accuracy: correct faces / faces over the whole split, as
//                   human_segmentation_original.py counts them (each file's own
//                   face accuracy goes to the per-file scores)
#include <cstdint>
#include <vector>

#include "geograd/models/diffusionnet/data.h"
#include "geograd/models/file_score.h"

namespace geograd::models::diffusionnet {

// Softmax probabilities in eval mode without a graph: (1, C) for a classifier,
// (F, C) for a face segmenter, (V, C) per vertex.
Tensor predict(DiffusionNet& net, const MeshExample& example, const ModelConfig& config);

struct EvalResult {
  int64_t meshes = 0;
  double accuracy = 0;  // classification accuracy or pooled face accuracy
  std::vector<FileScore> files;
};
EvalResult evaluate(DiffusionNet& net, const std::vector<MeshExample>& examples, const ModelConfig& config);

}  // namespace geograd::models::diffusionnet
