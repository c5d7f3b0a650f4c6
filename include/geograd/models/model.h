#pragma once
// A trained model of any family, as the commands use it: classify files,
// segment a file, measure accuracy on a dataset split. Each family implements
// it over its own checkpoint (models/family.h loads one by its metadata); a
// call the model's task does not allow throws geograd::Error saying which
// command to use instead.
#include <cstdint>
#include <string>
#include <vector>

#include "geograd/models/classification.h"
#include "geograd/models/file_score.h"
#include "geograd/models/task.h"

namespace geograd::models {

// The labels of one input file, on the input itself: a mesh (its faces) or a
// point cloud (its points), plus what a family adds.
struct Segmentation {
  std::string path;
  std::vector<double> vertices;  // a mesh: V x 3 (as the model saw it: repairs applied)
  std::vector<int32_t> faces;    // F x 3
  std::vector<int32_t> face_labels;
  std::vector<double> points;    // a point cloud: every point, P x 3
  std::vector<int32_t> point_labels;
  std::vector<int32_t> edge_labels;  // MeshCNN: one per edge, in MeshCNN's edge order (.eseg)
  // Point models: the points the network labelled (N x 3, in the file's frame)
  // and their labels; the input's labels come from the nearest of them.
  std::vector<double> model_points;
  std::vector<int32_t> model_labels;
  std::vector<std::string> warnings;  // what reading the input repaired
  bool is_mesh() const { return !faces.empty(); }
};

struct EvalRequest {
  std::string data_dir;
  std::string split = "test";
  int batch_size = 16;
  std::string cache_dir;  // where packed label archives are unpacked (default: the system temp dir)
};

// One measured number: its JSON key, and the line that presents it in text
// (empty: JSON only, e.g. a key that repeats another metric under a common name).
struct Metric {
  std::string key;
  std::string text;
  double value = 0;
};

struct Evaluation {
  Task task = Task::Classification;
  std::string unit;  // what was counted: "meshes", "clouds"
  int64_t count = 0;
  std::vector<Metric> metrics;  // "accuracy" first: the headline metric of the family
  std::vector<FileScore> files;  // one per input, in split order
  std::vector<std::string> warnings;
};

class Model {
 public:
  virtual ~Model() = default;
  virtual Task task() const = 0;
  virtual const std::vector<std::string>& class_names() const = 0;
  // inputs: files, or directories walked for the files the model reads.
  // keep_going: a file that cannot be read gets a result holding its error
  // (Classification::error) and the others are still classified.
  virtual std::vector<Classification> classify(const std::vector<std::string>& inputs, bool keep_going = false) = 0;
  virtual Segmentation segment(const std::string& path) = 0;
  virtual Evaluation evaluate(const EvalRequest& request) = 0;
};

}  // namespace geograd::models
