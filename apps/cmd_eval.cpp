// geograd eval --model MODEL --data DIR [--split test] [--json]: accuracy on a
// dataset split; for segmentation the reference's soft, area-weighted edge
// accuracy (the `accuracy` key), hard edge accuracy and hard per-face accuracy.
// Point models (by the checkpoint's architecture): accuracy and mean-class
// accuracy (classification), per-point accuracy and mean IoU (segmentation).
#include <filesystem>
#include <memory>
#include <ostream>

#include "cli.h"
#include "geograd/models/meshcnn/data.h"
#include "geograd/models/meshcnn/evaluate.h"
#include "geograd/models/meshcnn/model_file.h"
#include "geograd/models/points/evaluate.h"
#include "geograd/models/points/inference.h"
#include "geograd/models/points/model_file.h"

namespace geograd::cli {

namespace {
void eval_points(const std::string& model_path, const std::string& data, const std::string& split, int batch,
                 bool json) {
  using namespace models::points;
  PointModel model = load_point_model(model_path);
  const PointModelConfig& c = model.config;
  const mesh::MeshDataset listing = list_point_split(data, split, c.task);
  GEOGRAD_CHECK(listing.classes == model.class_names, data, " has other classes than the model ", model_path,
                " was trained on");
  GEOGRAD_CHECK(!listing.samples.empty(), data, ": the ", split, " split has no files");
  const PointEvalResult r = evaluate(*model.net, load_split(listing, c.task, cloud_options(model)), c, batch);
  const bool seg = c.task == "seg";
  if (json) {
    nlohmann::ordered_json j = {{"model", model_path}, {"data", data}, {"split", split},
                                {"task", seg ? "segmentation" : "classification"}, {"clouds", r.clouds},
                                {"accuracy", r.accuracy}};
    if (seg)
      j["miou"] = r.miou;
    else
      j["mean_class_accuracy"] = r.mean_class_accuracy;
    if (r.has_faces) j["face_accuracy"] = r.face_accuracy;
    print_json(j);
    return;
  }
  out() << split << " split of " << data << ": " << r.clouds << " clouds\n";
  if (seg) {
    out() << "point accuracy " << r.accuracy << "\nmean IoU over parts " << r.miou << "\n";
    if (r.has_faces) out() << "face accuracy " << r.face_accuracy << " (each face labelled by its nearest point)\n";
  } else {
    out() << "accuracy " << r.accuracy << "\nmean class accuracy " << r.mean_class_accuracy << "\n";
  }
}
}  // namespace

Command add_eval_command(CLI::App& app, const Globals& globals) {
  struct Options {
    std::string model, data, split = "test", cache;
    int batch = 16;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("eval", "Measure a trained model's accuracy on a dataset split");
  sub->add_option("--model", opt->model, "A checkpoint (.safetensors)")->required();
  sub->add_option("--data", opt->data, "Dataset root (MeshCNN layout, or point clouds for point models)")->required()->check(CLI::ExistingDirectory);
  sub->add_option("--split", opt->split, "Which split")->check(CLI::IsMember({"train", "test"}));
  sub->add_option("--batch", opt->batch, "Meshes or clouds per batch")->check(CLI::PositiveNumber);
  sub->add_option("--cache", opt->cache, "Where packed soft labels are unpacked (default: the system temp dir)");
  sub->add_flag("--json", opt->json, "Print the result as JSON");
  return {sub, [opt, &globals] {
            if (models::points::is_point_checkpoint(opt->model))
              return eval_points(opt->model, opt->data, opt->split, opt->batch, opt->json);
            using namespace models::meshcnn;
            MeshModel model = load_model(opt->model);
            const NetConfig& c = model.net->config();
            const std::string cache = opt->cache.empty() ? std::filesystem::temp_directory_path().string() : opt->cache;
            const mesh::MeshDataset listing = list_split(c, opt->data, opt->split, cache);
            GEOGRAD_CHECK(listing.classes == model.class_names, opt->data, " has other classes than the model ",
                          opt->model, " was trained on");
            const MeshSplit split(listing, c, model.stats);
            if (const std::string repairs = split.repair_summary(); !repairs.empty()) warn(globals, {repairs});
            const EvalResult r = evaluate(*model.net, split, opt->batch);
            const bool seg = c.task == TaskKind::Segmentation;
            if (opt->json) {
              nlohmann::ordered_json j = {{"model", opt->model}, {"data", opt->data}, {"split", opt->split},
                                          {"task", seg ? "segmentation" : "classification"},
                                          {"meshes", r.meshes}, {"accuracy", r.accuracy}};
              if (seg) {
                if (r.has_soft) j["soft_accuracy"] = r.soft_accuracy;
                j["edge_accuracy"] = r.edge_accuracy;
                j["face_accuracy"] = r.face_accuracy;
              }
              print_json(j);
              return;
            }
            out() << opt->split << " split of " << opt->data << ": " << r.meshes << " meshes\n";
            if (!seg) {
              out() << "accuracy " << r.accuracy << "\n";
              return;
            }
            if (r.has_soft) out() << "soft edge accuracy (area-weighted, MeshCNN's metric) " << r.soft_accuracy << "\n";
            out() << "hard edge accuracy " << r.edge_accuracy << "\nhard face accuracy " << r.face_accuracy << "\n";
          }};
}

}  // namespace geograd::cli
