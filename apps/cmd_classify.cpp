// geograd classify --model MODEL INPUT... [--json]: the class of each input file
// (a mesh, or for point models also a point cloud), with any model family's
// classification checkpoint.
#include <iomanip>
#include <limits>
#include <memory>
#include <ostream>

#include "cli.h"
#include "geograd/models/family.h"

namespace geograd::cli {

Command add_classify_command(CLI::App& app, const Globals& globals) {
  struct Options {
    std::string model;
    std::vector<std::string> inputs;
    int top = 3;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("classify", "Classify meshes or point clouds with a trained model");
  sub->add_option("--model", opt->model, "A classification checkpoint (.safetensors)")->required();
  sub->add_option("inputs", opt->inputs, "Mesh or point-cloud files, or directories of them")->required();
  sub->add_option("--top", opt->top, "Classes listed per input in the text output")->check(number_in(1, std::numeric_limits<double>::infinity()));
  sub->add_flag("--json", opt->json, "Print every class probability as JSON");
  return {sub, [opt, &globals] {
            const std::unique_ptr<models::Model> model = models::load_model(opt->model);
            const std::vector<std::string>& class_names = model->class_names();
            const std::vector<models::Classification> results = model->classify(opt->inputs);
            for (const auto& r : results) warn(globals, r.warnings);
            if (opt->json) {
              nlohmann::ordered_json arr = nlohmann::ordered_json::array();
              for (const auto& r : results) {
                nlohmann::ordered_json probs;
                for (size_t c = 0; c < r.probabilities.size(); ++c) probs[class_names[c]] = r.probabilities[c];
                arr.push_back({{"file", r.path}, {"class", class_names[r.label]}, {"probabilities", probs},
                               {"warnings", r.warnings}});
              }
              print_json(arr);
              return;
            }
            for (const auto& r : results) {
              std::vector<size_t> order(r.probabilities.size());
              for (size_t c = 0; c < order.size(); ++c) order[c] = c;
              std::sort(order.begin(), order.end(),
                        [&](size_t a, size_t b) { return r.probabilities[a] > r.probabilities[b]; });
              out() << printable(r.path) << ": " << printable(class_names[r.label]);
              for (size_t k = 0; k < std::min<size_t>(opt->top, order.size()); ++k)
                out() << (k ? ", " : "  (") << printable(class_names[order[k]]) << " " << std::fixed << std::setprecision(3)
                      << r.probabilities[order[k]];
              out() << ")\n" << std::defaultfloat;
            }
          }};
}

}  // namespace geograd::cli
