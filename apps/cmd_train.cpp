// geograd train --preset NAME --data DIR --out MODEL.safetensors [overrides]
// Trains a model from a preset (MeshCNN's reference configurations) on a dataset
// folder, with progress on stderr and a summary on stdout (--json for JSON).
#include <filesystem>
#include <memory>
#include <optional>
#include <ostream>

#include "cli.h"
#include "geograd/models/meshcnn/train.h"

namespace geograd::cli {

Command add_train_command(CLI::App& app, const Globals& globals) {
  struct Options {
    models::meshcnn::TrainRequest req;
    std::string feature_mode = "parity", pool_mode = "parity";
    int epochs = 0, batch = 0, num_aug = 0, resblocks = -1, stop_after = 0;
    double lr = 0;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  std::string presets;
  for (const auto& p : models::meshcnn::presets()) presets += (presets.empty() ? "" : ", ") + p.name;
  CLI::App* sub = app.add_subcommand("train", "Train a model on a dataset folder (MeshCNN layout)");
  sub->add_option("--preset", opt->req.preset, "Configuration: " + presets)->required();
  sub->add_option("--data", opt->req.data_dir, "Dataset root (<class>/{train,test}/*.obj or {train,test}/ + seg/)")
      ->required()
      ->check(CLI::ExistingDirectory);
  sub->add_option("--out", opt->req.out_path, "Best checkpoint; MODEL.last.safetensors, MODEL.metrics.jsonl and "
                                              "MODEL.curves.svg are written beside it")
      ->required();
  sub->add_option("--epochs", opt->epochs, "Total epochs (half at the initial lr, half decaying to 0)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--batch", opt->batch, "Meshes per batch")->check(CLI::PositiveNumber);
  sub->add_option("--lr", opt->lr, "Initial learning rate (Adam)")->check(CLI::PositiveNumber);
  sub->add_option("--num-aug", opt->num_aug, "Cached augmented variants per training mesh")->check(CLI::PositiveNumber);
  sub->add_option("--ncf", opt->req.ncf, "Channels per level (default: the preset's)")->expected(1, 16);
  sub->add_option("--pool-res", opt->req.pool_res, "Edges after each pool (default: the preset's)")->expected(1, 16);
  sub->add_option("--resblocks", opt->resblocks, "Residual blocks per level (default: the preset's)")
      ->check(CLI::NonNegativeNumber);
  sub->add_flag("--fresh-augment", opt->req.fresh_augment, "Draw a new augmentation every epoch instead");
  sub->add_option("--seed", opt->req.seed, "Seed of every random choice (same seed + threads = same model)");
  sub->add_option("--resume", opt->req.resume_path, "Continue from a MODEL.last.safetensors")
      ->check(CLI::ExistingFile);
  sub->add_option("--stop-after", opt->stop_after, "End after this epoch of the schedule (continue with --resume)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--features", opt->feature_mode, "Edge features: parity (as the reference) or exact")
      ->check(CLI::IsMember({"parity", "exact"}));
  sub->add_option("--pool", opt->pool_mode, "Pooling rules: parity (as the reference) or exact")
      ->check(CLI::IsMember({"parity", "exact"}));
  sub->add_flag("--json", opt->json, "Print the summary as JSON");
  return {sub, [opt, &globals] {
            models::meshcnn::TrainRequest req = opt->req;
            if (opt->epochs) req.epochs = opt->epochs;
            if (opt->batch) req.batch_size = opt->batch;
            if (opt->lr > 0) req.lr = opt->lr;
            if (opt->num_aug) req.num_aug = opt->num_aug;
            if (opt->resblocks >= 0) req.resblocks = opt->resblocks;
            if (opt->stop_after) req.stop_after = opt->stop_after;
            req.feature_mode = mesh::parse_feature_mode(opt->feature_mode);
            req.pool_mode = opt->pool_mode == "parity" ? mesh::PoolMode::parity : mesh::PoolMode::exact;
            req.quiet = globals.quiet;
            const train::TrainSummary s = models::meshcnn::train_meshcnn(req);
            const train::EpochRecord& last = s.last();
            const double last_acc = last.test.count("accuracy") ? last.test.at("accuracy") : last.train_accuracy;
            if (opt->json) {
              nlohmann::ordered_json j = {{"model", req.out_path},
                                          {"epochs", last.epoch},
                                          {"best_epoch", s.best_epoch},
                                          {"best_accuracy", s.best_accuracy},
                                          {"final_accuracy", last_acc},
                                          {"final_loss", last.loss},
                                          {"seconds", s.total_seconds}};
              for (const auto& [k, v] : last.test) j["final_" + k] = v;
              print_json(j);
              return;
            }
            out() << "trained " << req.preset << " for " << last.epoch << " epochs in " << s.total_seconds << " s\n"
                  << "best test accuracy " << s.best_accuracy << " (epoch " << s.best_epoch << "), final "
                  << last_acc << "\n"
                  << "model: " << req.out_path << "\n";
          }};
}

}  // namespace geograd::cli
