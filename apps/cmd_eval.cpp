// geograd eval --model MODEL --data DIR [--split test] [--per-file] [--json]:
// accuracy on a dataset split; for segmentation the reference's soft,
// area-weighted edge accuracy (the `accuracy` key), hard edge accuracy and hard
// per-face accuracy. Point models (by the checkpoint's architecture): accuracy and
// mean-class accuracy (classification), per-point accuracy and mean IoU
// (segmentation). --per-file adds each file's result (true and predicted class,
// or the file's accuracy), under "files" in JSON.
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
struct EvalOptions {
  std::string model, data, split = "test", cache;
  int batch = 16;
  bool json = false, per_file = false;
};

// --per-file: an entry per file under "files" (JSON), or a line per file.
void report_files(const std::vector<models::FileScore>& files, const std::vector<std::string>& classes, bool seg,
                  nlohmann::ordered_json* json) {
  if (json) {
    nlohmann::ordered_json& list = (*json)["files"] = nlohmann::ordered_json::array();
    for (const models::FileScore& f : files) {
      nlohmann::ordered_json e = {{"file", f.path}};
      if (seg) {
        e["accuracy"] = f.accuracy;
        if (f.face_accuracy >= 0) e["face_accuracy"] = f.face_accuracy;
      } else {
        e["class"] = classes.at(f.truth), e["predicted"] = classes.at(f.predicted);
      }
      list.push_back(std::move(e));
    }
    return;
  }
  out() << "per file:\n";
  for (const models::FileScore& f : files) {
    out() << "  " << f.path << ": ";
    if (seg) {
      out() << "accuracy " << f.accuracy;
      if (f.face_accuracy >= 0) out() << ", face accuracy " << f.face_accuracy;
    } else {
      out() << classes.at(f.truth) << (f.truth == f.predicted ? "" : ", predicted " + classes.at(f.predicted));
    }
    out() << "\n";
  }
}

void eval_points(const EvalOptions& o) {
  using namespace models::points;
  PointModel model = load_point_model(o.model);
  const PointModelConfig& c = model.config;
  const mesh::MeshDataset listing = list_point_split(o.data, o.split, c.task);
  GEOGRAD_CHECK(listing.classes == model.class_names, o.data, " has other classes than the model ", o.model,
                " was trained on");
  GEOGRAD_CHECK(!listing.samples.empty(), o.data, ": the ", o.split, " split has no files");
  const PointEvalResult r = evaluate(*model.net, load_split(listing, c.task, cloud_options(model)), c, o.batch);
  const bool seg = c.task == "seg";
  if (o.json) {
    nlohmann::ordered_json j = {{"model", o.model}, {"data", o.data}, {"split", o.split},
                                {"task", seg ? "segmentation" : "classification"}, {"clouds", r.clouds},
                                {"accuracy", r.accuracy}};
    if (seg)
      j["miou"] = r.miou;
    else
      j["mean_class_accuracy"] = r.mean_class_accuracy;
    if (r.has_faces) j["face_accuracy"] = r.face_accuracy;
    if (o.per_file) report_files(r.files, model.class_names, seg, &j);
    print_json(j);
    return;
  }
  out() << o.split << " split of " << o.data << ": " << r.clouds << " clouds\n";
  if (seg) {
    out() << "point accuracy " << r.accuracy << "\nmean IoU over parts " << r.miou << "\n";
    if (r.has_faces) out() << "face accuracy " << r.face_accuracy << " (each face labelled by its nearest point)\n";
  } else {
    out() << "accuracy " << r.accuracy << "\nmean class accuracy " << r.mean_class_accuracy << "\n";
  }
  if (o.per_file) report_files(r.files, model.class_names, seg, nullptr);
}
}  // namespace

Command add_eval_command(CLI::App& app, const Globals& globals) {
  auto opt = std::make_shared<EvalOptions>();
  CLI::App* sub = app.add_subcommand("eval", "Measure a trained model's accuracy on a dataset split");
  sub->add_option("--model", opt->model, "A checkpoint (.safetensors)")->required();
  sub->add_option("--data", opt->data, "Dataset root (MeshCNN layout, or point clouds for point models)")->required()->check(CLI::ExistingDirectory);
  sub->add_option("--split", opt->split, "Which split")->check(CLI::IsMember({"train", "test"}));
  sub->add_option("--batch", opt->batch, "Meshes or clouds per batch")->check(CLI::PositiveNumber);
  sub->add_option("--cache", opt->cache, "Where packed soft labels are unpacked (default: the system temp dir)");
  sub->add_flag("--per-file", opt->per_file, "Also give each file's result");
  sub->add_flag("--json", opt->json, "Print the result as JSON");
  return {sub, [opt, &globals] {
            if (models::points::is_point_checkpoint(opt->model)) return eval_points(*opt);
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
              if (opt->per_file) report_files(r.files, model.class_names, seg, &j);
              print_json(j);
              return;
            }
            out() << opt->split << " split of " << opt->data << ": " << r.meshes << " meshes\n";
            if (!seg) {
              out() << "accuracy " << r.accuracy << "\n";
            } else {
              if (r.has_soft)
                out() << "soft edge accuracy (area-weighted, MeshCNN's metric) " << r.soft_accuracy << "\n";
              out() << "hard edge accuracy " << r.edge_accuracy << "\nhard face accuracy " << r.face_accuracy << "\n";
            }
            if (opt->per_file) report_files(r.files, model.class_names, seg, nullptr);
          }};
}

}  // namespace geograd::cli
