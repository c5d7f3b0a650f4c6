// The point-cloud networks (DGCNN, PointNet, PointNet++) as one model family
// (models/family.h): they share presets, data, training and inference code.
#include "geograd/models/family.h"
#include "geograd/models/pointcloud/config_json.h"
#include "geograd/models/pointcloud/evaluate.h"
#include "geograd/models/pointcloud/inference.h"
#include "geograd/models/pointcloud/train.h"

namespace geograd::models::pointcloud {

namespace {

class PointCloudModel final : public Model {
 public:
  explicit PointCloudModel(std::string path) : path_(std::move(path)), model_(load_point_model(path_)) {}

  Task task() const override { return model_.config.task; }
  const std::vector<std::string>& class_names() const override { return model_.class_names; }

  std::vector<Classification> classify(const std::vector<std::string>& inputs, bool keep_going) override {
    return classify_files(model_, collect_point_files(inputs), 16, keep_going);
  }

  Segmentation segment(const std::string& path) override {
    CloudSegmentation s = segment_file(model_, path);
    Segmentation out;
    out.path = path;
    out.vertices = std::move(s.vertices);
    out.faces = std::move(s.faces);
    out.face_labels = std::move(s.face_labels);
    out.points = std::move(s.input_points);
    out.point_labels = std::move(s.input_labels);
    out.model_points = std::move(s.points);
    out.model_labels = std::move(s.labels);
    out.warnings = std::move(s.warnings);
    return out;
  }

  Evaluation evaluate(const EvalRequest& request) override {
    const PointModelConfig& c = model_.config;
    const Dataset listing = list_point_split(request.data_dir, request.split, c.task);
    GEOGRAD_CHECK(listing.classes == model_.class_names, request.data_dir, " has other classes than the model ", path_,
                  " was trained on");
    GEOGRAD_CHECK(!listing.samples.empty(), request.data_dir, ": the ", request.split, " split has no files");
    const PointEvalResult r =
        pointcloud::evaluate(*model_.net, load_split(listing, c.task, cloud_options(model_)), c, request.batch_size);
    Evaluation e;
    e.task = c.task;
    e.unit = "clouds";
    e.count = r.clouds;
    if (e.task == Task::Segmentation)
      e.metrics = {{"accuracy", "point accuracy", r.accuracy}, {"miou", "mean IoU over parts", r.miou}};
    else
      e.metrics = {{"accuracy", "accuracy", r.accuracy},
                   {"mean_class_accuracy", "mean class accuracy", r.mean_class_accuracy}};
    if (r.has_faces)
      e.metrics.push_back({"face_accuracy", "face accuracy (each face labelled by its nearest point)", r.face_accuracy});
    e.files = r.files;
    return e;
  }

 private:
  std::string path_;
  PointModel model_;
};

std::vector<PresetInfo> preset_infos() {
  std::vector<PresetInfo> out;
  for (const PointPreset& p : point_presets()) out.push_back({p.name, p.summary, p.config.task});
  return out;
}

}  // namespace

const Family& family() {
  static const Family f{"pointcloud",
                        "point-model",
                        preset_infos(),
                        train_options(),
                        point_architectures(),
                        [](const TrainRequest& request) { return train_points(request); },
                        load_as<PointCloudModel>};
  return f;
}

}  // namespace geograd::models::pointcloud
