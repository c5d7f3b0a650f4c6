#pragma once
// Using a trained MeshCNN model on mesh files: class probabilities per mesh, or
// per-edge and per-face labels of one mesh (per-face as in evaluate.h: argmax of
// the face's three edges' summed probabilities).
#include <string>
#include <vector>

#include "geograd/models/classification.h"
#include "geograd/models/meshcnn/model_file.h"

namespace geograd::models::meshcnn {

using models::Classification;
// keep_going: a file that cannot be read becomes a result holding its error
// (models/classification.h) instead of stopping the call.
std::vector<Classification> classify(MeshModel& model, const std::vector<std::string>& paths, int batch_size = 16,
                                     bool keep_going = false);

struct Segmentation {
  std::string path;
  std::vector<double> vertices;       // V x 3, the mesh as prepared (non-manifold faces dropped)
  std::vector<int32_t> faces;         // F x 3
  std::vector<int32_t> edge_labels;   // E, MeshCNN edge order
  std::vector<int32_t> face_labels;   // F
  std::vector<float> edge_probabilities;  // E x nclasses
  std::vector<std::string> warnings;      // the preparation's repairs (mesh::PreparedMesh::warnings)
};
Segmentation segment(MeshModel& model, const std::string& path);

// Mesh files under each input: a file is taken as is; a directory contributes its
// .obj/.off/.ply/.stl files, recursively, sorted by path. Throws IoError for a
// missing input.
std::vector<std::string> collect_mesh_files(const std::vector<std::string>& inputs);

}  // namespace geograd::models::meshcnn
