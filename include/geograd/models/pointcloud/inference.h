#pragma once
// Using a trained point model on files: meshes are sampled to the model's
// num_points (seed: the checkpoint's, per file as in training), point clouds give
// their first num_points points; both are normalised as in training.
#include <string>
#include <vector>

#include "geograd/models/classification.h"
#include "geograd/models/pointcloud/data.h"
#include "geograd/models/pointcloud/model_file.h"

namespace geograd::models::pointcloud {

using CloudClassification = models::Classification;
// How the model reads a file: its num_points, k, normals, and the checkpoint's seed.
CloudOptions cloud_options(const PointModel& model);

// keep_going: as meshcnn::classify's.
std::vector<CloudClassification> classify_files(PointModel& model, const std::vector<std::string>& paths,
                                                int batch_size = 16, bool keep_going = false);

// The model labels the num_points points it sees; the whole input then takes
// the label of the nearest of them: every point of a point cloud, and every face
// of a mesh (from the face's centroid), so a large cloud or a mesh is labelled
// throughout, not only where the model looked.
struct CloudSegmentation {
  std::string path;
  std::vector<double> points;        // N x 3: the model's points, in the file's coordinates
  std::vector<int32_t> labels;       // N
  std::vector<float> probabilities;  // N x num_classes
  // a point-cloud input: all of its points and their labels
  std::vector<double> input_points;  // P x 3
  std::vector<int32_t> input_labels;
  // a mesh input: its triangles and a label per face
  std::vector<double> vertices;  // V x 3
  std::vector<int32_t> faces;    // F x 3
  std::vector<int32_t> face_labels;
  std::vector<std::string> warnings;  // what reading the input repaired (PointExample::warnings)
  bool is_mesh() const { return !faces.empty(); }
};
CloudSegmentation segment_file(PointModel& model, const std::string& path);

// Files under each input: a file is taken as is; a directory contributes its
// point-cloud and mesh files (io::is_point_cloud_file), recursively, sorted.
// Throws IoError for a missing input or a directory without such files.
std::vector<std::string> collect_point_files(const std::vector<std::string>& inputs);

}  // namespace geograd::models::pointcloud
