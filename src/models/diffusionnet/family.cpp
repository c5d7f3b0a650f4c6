// DiffusionNet as a model family (models/family.h): its presets, its training
// options, and its checkpoints ("diffusionnet") as a Model.
#include "geograd/models/family.h"

#include "geograd/core/error.h"
#include "geograd/io/mesh_io.h"
#include "geograd/models/diffusionnet/evaluate.h"
#include "geograd/models/diffusionnet/model_file.h"
#include "geograd/models/diffusionnet/train.h"
#include "geograd/models/pointcloud/evaluate.h"

namespace geograd::models::diffusionnet {

namespace {

class DiffusionNetCheckpoint final : public Model {
 public:
  explicit DiffusionNetCheckpoint(std::string path) : path_(std::move(path)), model_(load_model(path_)) {
    load_.config = model_.config;
    load_.cache_dir = default_cache_dir();
  }

  Task task() const override { return model_.config.task; }
  const std::vector<std::string>& class_names() const override { return model_.class_names; }

  std::vector<Classification> classify(const std::vector<std::string>& inputs, bool keep_going) override {
    GEOGRAD_CHECK(task() == Task::Classification, path_, " is a segmentation model: use `geograd segment`");
    const std::vector<std::string> files = collect_files(inputs, io::is_mesh_file, "mesh files (.obj .off .ply .stl)");
    return classify_loaded<MeshExample>(
        files, [&](const std::string& p) { return load_mesh(p, load_); },
        [&](const std::vector<const MeshExample*>& meshes) {
          const int64_t C = static_cast<int64_t>(model_.class_names.size());
          Tensor probs = Tensor::empty(Shape{static_cast<int64_t>(meshes.size()), C});
          for (size_t i = 0; i < meshes.size(); ++i) {
            const Tensor p = predict(*model_.net, *meshes[i], model_.config);
            std::copy(p.data<float>(), p.data<float>() + C, probs.data<float>() + i * C);
          }
          return probs;
        },
        keep_going);
  }

  Segmentation segment(const std::string& path) override {
    GEOGRAD_CHECK(task() == Task::Segmentation, path_, " is a classification model: use `geograd classify`");
    const MeshExample ex = load_mesh(path, load_);
    Segmentation out;
    out.path = path;
    out.vertices = ex.vertices;
    out.faces = ex.faces;
    out.face_labels = pointcloud::argmax_rows(predict(*model_.net, ex, model_.config));
    out.warnings = ex.warnings;
    return out;
  }

  Evaluation evaluate(const EvalRequest& request) override {
    const bool seg = task() == Task::Segmentation;
    const Dataset listing = list_split(model_.config, request.data_dir, request.split);
    GEOGRAD_CHECK(listing.classes == model_.class_names, request.data_dir, " has other classes than the model ", path_,
                  " was trained on");
    GEOGRAD_CHECK(!listing.samples.empty(), request.data_dir, ": the ", request.split, " split has no meshes");
    LoadOptions load = load_;
    if (!request.cache_dir.empty()) load.cache_dir = request.cache_dir;
    const std::vector<MeshExample> examples = load_split(listing, load);
    const EvalResult r = diffusionnet::evaluate(*model_.net, examples, model_.config);
    Evaluation e;
    e.task = task();
    e.unit = "meshes";
    e.count = r.meshes;
    if (seg)
      e.metrics = {{"accuracy", "", r.accuracy},
                   {"face_accuracy", "face accuracy (correct faces / faces of the split)", r.accuracy}};
    else
      e.metrics = {{"accuracy", "accuracy", r.accuracy}};
    e.files = r.files;
    for (const MeshExample& ex : examples) e.warnings.insert(e.warnings.end(), ex.warnings.begin(), ex.warnings.end());
    return e;
  }

 private:
  std::string path_;
  DiffusionNetModel model_;
  LoadOptions load_;
};

std::vector<PresetInfo> preset_infos() {
  std::vector<PresetInfo> out;
  for (const Preset& p : presets()) out.push_back({p.name, p.summary, p.config.task});
  return out;
}

}  // namespace

const Family& family() {
  static const Family f{"diffusionnet",        "DiffusionNet",      preset_infos(), train_options(),
                        {kArchitecture},       train_diffusionnet, load_as<DiffusionNetCheckpoint>};
  return f;
}

}  // namespace geograd::models::diffusionnet
