#pragma once
// Running a point network on clouds, and the metrics the references report:
//   classification  overall accuracy (correct clouds / clouds) and mean-class
//                   accuracy (per-class recall averaged over the classes present
//                   in the truth: DGCNN's balanced_accuracy_score)
//   segmentation    per-point accuracy over all points, and mean IoU over parts:
//                   per cloud, the IoU of every part label (a part absent from
//                   both prediction and truth scores 1, PointNet's protocol),
//                   averaged over the parts, then over clouds. Our segmentation
//                   sets hold one object category, so "parts" are all labels.
//                   Clouds sampled from labelled meshes also give per-face
//                   accuracy, as MeshCNN's hard face metric: every face takes the
//                   label of the point nearest to its centroid (what `segment`
//                   colours), against its own label; per mesh, then the mean.
#include <cstdint>
#include <vector>

#include "geograd/models/file_score.h"
#include "geograd/models/pointcloud/data.h"

namespace geograd::models::pointcloud {

// Softmax probabilities in eval mode without a graph, batch by batch:
// classification (S, C); segmentation (S, N, C).
Tensor predict(PointNetwork& net, const std::vector<const PointExample*>& examples, const PointModelConfig& config,
               int batch_size);

struct ClassificationMetrics {
  double accuracy = 0, mean_class_accuracy = 0;
};
ClassificationMetrics classification_metrics(const std::vector<int32_t>& predicted, const std::vector<int32_t>& truth,
                                             int num_classes);

struct SegmentationMetrics {
  double accuracy = 0, miou = 0;
  std::vector<double> cloud_accuracy;  // per cloud (their mean is `accuracy`: clouds have one size)
};
// predicted, truth: clouds x points labels, row-major.
SegmentationMetrics segmentation_metrics(const std::vector<int32_t>& predicted, const std::vector<int32_t>& truth,
                                         int64_t clouds, int num_classes);

struct PointEvalResult {
  int64_t clouds = 0;
  double accuracy = 0;
  double mean_class_accuracy = 0;  // classification
  double miou = 0;                 // segmentation
  double face_accuracy = 0;        // segmentation of meshes
  bool has_faces = false;          // every cloud came from a labelled mesh
  // One per cloud, in input order; a segmentation's accuracy is per point (clouds
  // have the same size, so the split's accuracy is their mean, as face accuracy is).
  std::vector<FileScore> files;
};
PointEvalResult evaluate(PointNetwork& net, const std::vector<PointExample>& examples, const PointModelConfig& config,
                         int batch_size);

// Argmax over the last dim of (..., C) probabilities.
std::vector<int32_t> argmax_rows(const Tensor& probabilities);

// labels[the nearest of `points` to each query] (x, y, z rows in one frame; T is
// float or double).
template <class T>
std::vector<int32_t> nearest_labels(const std::vector<T>& queries, const std::vector<T>& points,
                                    const int32_t* labels);

}  // namespace geograd::models::pointcloud
