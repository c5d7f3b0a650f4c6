// geograd sample --data DIR --points N --seed S --out FILE.safetensors [--task cls|seg] [--json]:
// the point clouds a point-model training run would see (same listing, sampling,
// seeds and normalisation), written as one safetensors file for the PyTorch peer
// scripts (layout in models/sample_export.h).
#include <limits>
#include <map>
#include <memory>
#include <ostream>

#include "cli.h"
#include "geograd/models/sample_export.h"

namespace geograd::cli {

Command add_sample_command(CLI::App& app, const Globals& globals) {
  struct Options {
    models::SampleRequest req;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("sample", "Write a dataset's sampled point clouds to one .safetensors file");
  sub->add_option("--data", opt->req.data_dir, "Dataset root (as for `train` with a point-model preset)")
      ->required()
      ->check(CLI::ExistingDirectory);
  sub->add_option("--out", opt->req.out_path, "File to write (.safetensors)")->required()->check(output_named(".safetensors", true));
  sub->add_option("--points", opt->req.num_points, "Points per cloud")->check(number_in(1, std::numeric_limits<double>::infinity()));
  sub->add_option("--seed", opt->req.seed, "Sampling seed (as `train --seed`)")->check(seed_value());
  sub->add_option("--task", opt->req.task, "cls: <class>/ folders; seg: MeshCNN segmentation layout")
      ->transform(CLI::CheckedTransformer(
          std::map<std::string, models::Task>{{"cls", models::Task::Classification}, {"seg", models::Task::Segmentation}}));
  sub->add_flag("--json", opt->json, "Print the counts as JSON");
  return {sub, [opt, &globals] {
            const models::SampleSummary s = models::write_sampled_dataset(opt->req);
            if (opt->json) {
              print_json({{"file", opt->req.out_path}, {"train", s.train}, {"test", s.test}, {"classes", s.classes},
                          {"points", opt->req.num_points}, {"seed", opt->req.seed}});
              return;
            }
            out() << "wrote " << opt->req.out_path << ": " << s.train << " train + " << s.test << " test clouds of "
                  << opt->req.num_points << " points, " << s.classes << " classes\n";
          }};
}

}  // namespace geograd::cli
