// Vertex segmenters on mesh vertex graphs (GCN or GAT blocks, graph/) as one model
// family (models/family.h).
#include "geograd/core/error.h"
#include "geograd/models/family.h"
#include "geograd/models/meshgraph/evaluate.h"
#include "geograd/models/meshgraph/model_file.h"
#include "geograd/models/meshgraph/train.h"

namespace geograd::models::meshgraph {

namespace {

class MeshGraphSegmenter final : public Model {
 public:
  explicit MeshGraphSegmenter(std::string path) : path_(std::move(path)), model_(load_meshgraph_model(path_)) {}

  Task task() const override { return Task::Segmentation; }
  const std::vector<std::string>& class_names() const override { return model_.class_names; }

  std::vector<Classification> classify(const std::vector<std::string>&, bool) override {
    throw Error("this model segments meshes; use `geograd segment`");
  }

  Segmentation segment(const std::string& path) override {
    const MeshGraphExample ex = load_mesh_graph(path, model_.config);
    const std::vector<std::vector<float>> probs = predict(*model_.net, {&ex}, 1);
    Segmentation out;
    out.path = path;
    out.vertices = ex.vertices;
    out.faces = ex.faces;
    out.face_labels = face_predictions(probs[0], model_.config.num_classes, ex.faces);
    out.warnings = ex.warnings;
    return out;
  }

  Evaluation evaluate(const EvalRequest& request) override {
    const Dataset listing = list_segmentation(request.data_dir, request.split);
    GEOGRAD_CHECK(listing.classes == model_.class_names, request.data_dir, " has other classes than the model ", path_,
                  " was trained on");
    GEOGRAD_CHECK(!listing.samples.empty(), request.data_dir, ": the ", request.split, " split has no meshes");
    const std::vector<MeshGraphExample> examples = load_graph_split(listing, model_.config);
    const MeshGraphEvalResult r = meshgraph::evaluate(*model_.net, examples, request.batch_size);
    Evaluation e;
    e.task = Task::Segmentation;
    e.unit = "meshes";
    e.count = r.meshes;
    e.metrics = {{"accuracy", "", r.face_accuracy},
                 {"face_accuracy", "hard face accuracy (a face: its vertices' mean probabilities)", r.face_accuracy},
                 {"vertex_accuracy", "vertex accuracy (a vertex's label: the most common of its edges')",
                  r.vertex_accuracy}};
    int64_t repaired = 0;
    for (const MeshGraphExample& ex : examples) repaired += !ex.warnings.empty();
    if (repaired > 0)
      e.warnings.push_back(detail::concat(request.data_dir, ": ", repaired, " of ", r.meshes, " ", request.split,
                                          " meshes had faces dropped (zero area or non-manifold), as MeshCNN does"));
    e.files = r.files;
    return e;
  }

 private:
  std::string path_;
  MeshGraphModel model_;
};

std::vector<PresetInfo> preset_infos() {
  std::vector<PresetInfo> out;
  for (const MeshGraphPreset& p : meshgraph_presets()) out.push_back({p.name, p.summary, Task::Segmentation});
  return out;
}

}  // namespace

const Family& family() {
  static const Family f{"meshgraph",
                        "mesh-graph",
                        preset_infos(),
                        train_options(),
                        meshgraph_architectures(),
                        [](const TrainRequest& request) { return train_meshgraph(request); },
                        load_as<MeshGraphSegmenter>};
  return f;
}

}  // namespace geograd::models::meshgraph
