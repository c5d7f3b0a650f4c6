#include "geograd/models/meshcnn/inference.h"

#include <algorithm>

#include "geograd/core/error.h"
#include "geograd/io/mesh_io.h"
#include "geograd/models/dataset.h"
#include "geograd/models/meshcnn/evaluate.h"

namespace geograd::models::meshcnn {

namespace {
// A mesh far smaller than those the model was trained on still gets an answer;
// say how little it may mean (MeshCNN learns the resolution it was trained at).
std::vector<std::string> warnings_of(const mesh::PreparedMesh& prepared, const NetConfig& c) {
  std::vector<std::string> w = prepared.warnings;
  if (2 * prepared.num_edges() < c.ninput_edges)
    w.push_back(prepared.mesh.source + ": " + std::to_string(prepared.num_edges()) +
                " edges, under half the model's input size of " + std::to_string(c.ninput_edges) +
                ": the model has not seen meshes this coarse, its answer may mean little");
  return w;
}
}  // namespace

std::vector<Classification> classify(MeshModel& model, const std::vector<std::string>& paths, int batch_size,
                                     bool keep_going) {
  const NetConfig& c = model.net->config();
  GEOGRAD_CHECK(c.task == Task::Classification, "this model segments meshes; use `geograd segment`");
  struct Loaded {
    MeshInput input;
    std::vector<std::string> warnings;
  };
  const auto load = [&](const std::string& path) {
    const mesh::PreparedMesh prepared = prepare_for(path, c);
    return Loaded{make_input(prepared, model.stats), warnings_of(prepared, c)};
  };
  const auto probabilities = [&](const std::vector<const Loaded*>& loaded) {
    std::vector<const MeshInput*> inputs;
    for (const Loaded* l : loaded) inputs.push_back(&l->input);
    return predict(*model.net, inputs, batch_size);
  };
  return classify_loaded<Loaded>(paths, load, probabilities, keep_going);
}

Segmentation segment(MeshModel& model, const std::string& path) {
  const NetConfig& c = model.net->config();
  GEOGRAD_CHECK(c.task == Task::Segmentation, "this model classifies meshes; use `geograd classify`");
  const mesh::PreparedMesh prepared = prepare_for(path, c);
  const MeshInput input = make_input(prepared, model.stats);
  const Tensor probs = predict(*model.net, {&input}, 1);
  const int64_t E = input.num_edges, C = c.nclasses;
  Segmentation s;
  s.path = path;
  s.vertices = prepared.mesh.vertices;
  s.faces = prepared.mesh.faces;
  s.warnings = warnings_of(prepared, c);
  s.edge_probabilities.assign(probs.data<float>(), probs.data<float>() + E * C);
  s.edge_labels.resize(E);
  for (int64_t e = 0; e < E; ++e) {
    const float* p = s.edge_probabilities.data() + e * C;
    s.edge_labels[e] = static_cast<int32_t>(std::max_element(p, p + C) - p);
  }
  s.face_labels = face_predictions(s.edge_probabilities.data(), C, face_edge_ids(prepared.mesh));
  return s;
}

std::vector<std::string> collect_mesh_files(const std::vector<std::string>& inputs) {
  return collect_files(inputs, io::is_mesh_file, "mesh files (.obj .off .ply .stl)");
}

}  // namespace geograd::models::meshcnn
