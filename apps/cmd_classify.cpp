// geograd classify --model MODEL INPUT... [--json]: the class of each input file
// (a mesh, or for point models also a point cloud), with any model family's
// classification checkpoint.
#include <iomanip>
#include <iostream>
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
    bool json = false, keep_going = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("classify", "Classify meshes or point clouds with a trained model");
  sub->add_option("--model", opt->model, "A classification checkpoint (.safetensors)")->required();
  sub->add_option("inputs", opt->inputs, "Mesh or point-cloud files, or directories of them")->required();
  sub->add_option("--top", opt->top, "Classes listed per input in the text output")
      ->check(number_in(1, std::numeric_limits<double>::infinity()));
  sub->add_flag("--json", opt->json, "Print every class probability as JSON");
  sub->add_flag("--keep-going", opt->keep_going,
                "Classify every file that can be read; report the others one by one (an \"error\" per file in "
                "JSON) and exit 1 at the end");
  return {sub, [opt, &globals] {
            const std::unique_ptr<models::Model> model = models::load_model(opt->model);
            const std::vector<std::string>& class_names = model->class_names();
            const std::vector<models::Classification> results = model->classify(opt->inputs, opt->keep_going);
            size_t failed = 0;
            for (const auto& r : results) {
              warn(globals, r.warnings);
              if (!r.error.empty()) ++failed, std::cerr << "geograd: error: " << printable(r.error) << "\n";
            }
            // After the results are out: the command failed for these files.
            const auto report_failures = [&] {
              if (failed > 0)
                throw Error(std::to_string(failed) + " of " + std::to_string(results.size()) +
                            " files could not be classified");
            };
            if (opt->json) {
              nlohmann::ordered_json arr = nlohmann::ordered_json::array();
              for (const auto& r : results) {
                if (!r.error.empty()) {
                  arr.push_back({{"file", r.path}, {"error", r.error}});
                  continue;
                }
                nlohmann::ordered_json probs;
                for (size_t c = 0; c < r.probabilities.size(); ++c) probs[class_names[c]] = r.probabilities[c];
                arr.push_back({{"file", r.path}, {"class", class_names[r.label]}, {"probabilities", probs},
                               {"warnings", r.warnings}});
              }
              print_json(arr);
              return report_failures();
            }
            for (const auto& r : results) {
              if (!r.error.empty()) continue;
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
            report_failures();
          }};
}

}  // namespace geograd::cli
