#pragma once
// The sampled dataset as one safetensors file, so a PyTorch script trains on
// exactly the points geograd trains on (same listing, sampling, seeds and
// normalisation as point-model training, models/pointcloud/train.h):
//   points   (S, N, 3) float32, train clouds first, then test
//   normals  (S, N, 3) float32, only when every cloud has normals
//   labels   (S) int32 class ids (cls) or (S, N) point labels (seg)
//   split    (S) int32: 0 train, 1 test
// metadata: task, num_points, seed, classes and names (JSON arrays of strings,
// names in the order of the rows), root, and the layout protocol (models/pointcloud/data.h).
#include <cstdint>
#include <string>

#include "geograd/models/task.h"

namespace geograd::models {

struct SampleRequest {
  std::string data_dir, out_path;
  Task task = Task::Classification;
  int num_points = 1024;
  uint64_t seed = 0;
};

struct SampleSummary {
  int64_t train = 0, test = 0, classes = 0;
};

SampleSummary write_sampled_dataset(const SampleRequest& request);

}  // namespace geograd::models
