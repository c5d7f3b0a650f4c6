// MeshCNN as a model family (models/family.h): its presets, its training
// options, and its checkpoints ("meshcnn") as a Model.
#include <filesystem>

#include "geograd/models/family.h"
#include "geograd/models/meshcnn/evaluate.h"
#include "geograd/models/meshcnn/inference.h"
#include "geograd/models/meshcnn/train.h"

namespace geograd::models::meshcnn {

namespace {

class MeshCnnModel final : public Model {
 public:
  explicit MeshCnnModel(std::string path) : path_(std::move(path)), model_(load_model(path_)) {}

  Task task() const override { return model_.net->config().task; }
  const std::vector<std::string>& class_names() const override { return model_.class_names; }

  std::vector<Classification> classify(const std::vector<std::string>& inputs, bool keep_going) override {
    return meshcnn::classify(model_, collect_mesh_files(inputs), 16, keep_going);
  }

  models::Segmentation segment(const std::string& path) override {
    meshcnn::Segmentation s = meshcnn::segment(model_, path);
    models::Segmentation out;
    out.path = path;
    out.vertices = std::move(s.vertices);
    out.faces = std::move(s.faces);
    out.face_labels = std::move(s.face_labels);
    out.edge_labels = std::move(s.edge_labels);
    out.warnings = std::move(s.warnings);
    return out;
  }

  Evaluation evaluate(const EvalRequest& request) override {
    const NetConfig& c = model_.net->config();
    const std::string cache =
        request.cache_dir.empty() ? std::filesystem::temp_directory_path().string() : request.cache_dir;
    const Dataset listing = list_split(c, request.data_dir, request.split, cache);
    GEOGRAD_CHECK(listing.classes == model_.class_names, request.data_dir, " has other classes than the model ", path_,
                  " was trained on");
    const MeshSplit split(listing, c, model_.stats);
    const EvalResult r = meshcnn::evaluate(*model_.net, split, request.batch_size);
    Evaluation e;
    e.task = c.task;
    e.unit = "meshes";
    e.count = r.meshes;
    if (const std::string repairs = split.repair_summary(); !repairs.empty()) e.warnings.push_back(repairs);
    if (e.task == Task::Classification) {
      e.metrics = {{"accuracy", "accuracy", r.accuracy}};
    } else {
      e.metrics = {{"accuracy", "", r.accuracy}};
      if (r.has_soft)
        e.metrics.push_back({"soft_accuracy", "soft edge accuracy (area-weighted, MeshCNN's metric)", r.soft_accuracy});
      e.metrics.push_back({"edge_accuracy", "hard edge accuracy", r.edge_accuracy});
      e.metrics.push_back({"face_accuracy", "hard face accuracy", r.face_accuracy});
    }
    e.files = r.files;
    return e;
  }

 private:
  std::string path_;
  MeshModel model_;
};

std::vector<PresetInfo> preset_infos() {
  std::vector<PresetInfo> out;
  for (const Preset& p : presets()) out.push_back({p.name, p.summary, p.net.task});
  return out;
}

}  // namespace

const Family& family() {
  static const Family f{kArchitecture, "MeshCNN", preset_infos(), train_options(), {kArchitecture}, train_meshcnn,
                        load_as<MeshCnnModel>};
  return f;
}

}  // namespace geograd::models::meshcnn
