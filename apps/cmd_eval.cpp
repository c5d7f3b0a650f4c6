// geograd eval --model MODEL --data DIR [--split test] [--per-file] [--json]:
// a trained model's metrics on a dataset split, as its family measures them
// (MeshCNN segmentation: the reference's soft, area-weighted edge accuracy as
// `accuracy`, hard edge and face accuracy; point models: accuracy and mean-class
// accuracy, or per-point accuracy and mean IoU). --per-file adds each file's
// result (true and predicted class, or the file's accuracy), under "files" in JSON.
#include <limits>
#include <memory>
#include <ostream>

#include "cli.h"
#include "geograd/models/family.h"

namespace geograd::cli {

namespace {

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
    out() << "  " << printable(f.path) << ": ";
    if (seg) {
      out() << "accuracy " << f.accuracy;
      if (f.face_accuracy >= 0) out() << ", face accuracy " << f.face_accuracy;
    } else {
      out() << printable(classes.at(f.truth))
            << (f.truth == f.predicted ? "" : ", predicted " + printable(classes.at(f.predicted)));
    }
    out() << "\n";
  }
}

}  // namespace

Command add_eval_command(CLI::App& app, const Globals& globals) {
  struct Options {
    std::string model;
    models::EvalRequest req;
    bool json = false, per_file = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("eval", "Measure a trained model's accuracy on a dataset split");
  sub->add_option("--model", opt->model, "A checkpoint (.safetensors)")->required();
  sub->add_option("--data", opt->req.data_dir, "Dataset root (MeshCNN layout, or point clouds for point models)")
      ->required()
      ->check(CLI::ExistingDirectory);
  sub->add_option("--split", opt->req.split, "Which split")->check(CLI::IsMember({"train", "test"}));
  sub->add_option("--batch", opt->req.batch_size, "Meshes or clouds per batch")->check(number_in(1, std::numeric_limits<double>::infinity()));
  sub->add_option("--cache", opt->req.cache_dir,
                  "Where packed soft labels are unpacked and DiffusionNet caches operators (default: the system "
                  "temp dir)");
  sub->add_flag("--per-file", opt->per_file, "Also give each file's result");
  sub->add_flag("--json", opt->json, "Print the result as JSON");
  return {sub, [opt, &globals] {
            const std::unique_ptr<models::Model> model = models::load_model(opt->model);
            const models::Evaluation r = model->evaluate(opt->req);
            warn(globals, r.warnings);
            const bool seg = r.task == models::Task::Segmentation;
            const models::EvalRequest& q = opt->req;
            if (opt->json) {
              nlohmann::ordered_json j = {{"model", opt->model}, {"data", q.data_dir}, {"split", q.split},
                                          {"task", models::task_name(r.task)}, {r.unit, r.count}};
              for (const models::Metric& m : r.metrics) j[m.key] = m.value;
              if (opt->per_file) report_files(r.files, model->class_names(), seg, &j);
              print_json(j);
              return;
            }
            out() << q.split << " split of " << q.data_dir << ": " << r.count << " " << r.unit << "\n";
            for (const models::Metric& m : r.metrics)
              if (!m.text.empty()) out() << m.text << " " << m.value << "\n";
            if (opt->per_file) report_files(r.files, model->class_names(), seg, nullptr);
          }};
}

}  // namespace geograd::cli
