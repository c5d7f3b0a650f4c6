// geograd train --preset NAME --data DIR --out MODEL.safetensors [overrides]
// Trains a model from a preset on a dataset folder, with progress on stderr and a
// summary on stdout (--json for JSON). The preset picks the family: MeshCNN's
// reference configurations, or a point model (dgcnn-*, pointnet-*, pointnet2-*).
#include <filesystem>
#include <memory>
#include <optional>
#include <ostream>

#include "cli.h"
#include "geograd/models/meshcnn/train.h"
#include "geograd/models/points/train.h"

namespace geograd::cli {

namespace {

struct Options {
  models::meshcnn::TrainRequest req;
  std::string feature_mode = "parity", pool_mode = "parity", rotate;
  int epochs = 0, decay_epochs = -1, batch = 0, num_aug = 0, resblocks = -1, stop_after = 0, points = 0, k = 0;
  double lr = 0, flip_edges = -1, slide_verts = -1;
  bool scale_verts = false, normals = false, json = false;
};

// Flags of the other family are refused rather than silently ignored.
void refuse(const CLI::App& sub, const std::vector<const char*>& flags, const std::string& preset, const char* family) {
  for (const char* f : flags)
    GEOGRAD_CHECK(sub.count(f) == 0, f, " does not apply to ", family, " presets such as '", preset, "'");
}

train::TrainSummary train_mesh_model(const Options& o, const CLI::App& sub, bool quiet) {
  refuse(sub, {"--points", "--k", "--rotate", "--normals"}, o.req.preset, "MeshCNN");
  models::meshcnn::TrainRequest req = o.req;
  if (o.epochs) req.epochs = o.epochs;
  if (o.decay_epochs >= 0) req.decay_epochs = o.decay_epochs;
  if (o.batch) req.batch_size = o.batch;
  if (o.lr > 0) req.lr = o.lr;
  if (o.num_aug) req.num_aug = o.num_aug;
  if (o.flip_edges >= 0) req.flip_edges = o.flip_edges;
  if (o.slide_verts >= 0) req.slide_verts = o.slide_verts;
  if (o.scale_verts) req.scale_verts = true;
  if (o.resblocks >= 0) req.resblocks = o.resblocks;
  if (o.stop_after) req.stop_after = o.stop_after;
  req.feature_mode = mesh::parse_feature_mode(o.feature_mode);
  req.pool_mode = o.pool_mode == "parity" ? mesh::PoolMode::parity : mesh::PoolMode::exact;
  req.quiet = quiet;
  return models::meshcnn::train_meshcnn(req);
}

train::TrainSummary train_point_model(const Options& o, const CLI::App& sub, bool quiet) {
  refuse(sub, {"--decay-epochs", "--num-aug", "--flip-edges", "--slide-verts", "--scale-verts", "--ncf", "--pool-res",
               "--resblocks", "--fresh-augment", "--features", "--pool"},
         o.req.preset, "point-model");
  models::points::PointTrainRequest req;
  req.preset = o.req.preset;
  req.data_dir = o.req.data_dir;
  req.out_path = o.req.out_path;
  if (o.epochs) req.epochs = o.epochs;
  if (o.batch) req.batch_size = o.batch;
  if (o.lr > 0) req.lr = o.lr;
  if (o.points) req.num_points = o.points;
  if (o.k) req.k = o.k;
  if (!o.rotate.empty()) req.rotation = models::points::parse_rotation(o.rotate);
  req.normals = o.normals;
  if (o.stop_after) req.stop_after = o.stop_after;
  req.seed = o.req.seed;
  req.resume_path = o.req.resume_path;
  req.quiet = quiet;
  return models::points::train_points(req);
}

void print_summary(const train::TrainSummary& s, const std::string& preset, const std::string& model, bool json) {
  const train::EpochRecord& last = s.last();
  const double last_acc = last.test.count("accuracy") ? last.test.at("accuracy") : last.train_accuracy;
  if (json) {
    nlohmann::ordered_json j = {{"model", model},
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
  out() << "trained " << preset << " for " << last.epoch << " epochs in " << s.total_seconds << " s\n"
        << "best test accuracy " << s.best_accuracy << " (epoch " << s.best_epoch << "), final " << last_acc << "\n"
        << "model: " << model << "\n";
}

}  // namespace

Command add_train_command(CLI::App& app, const Globals& globals) {
  auto opt = std::make_shared<Options>();
  std::string presets;
  for (const auto& p : models::meshcnn::presets()) presets += (presets.empty() ? "" : ", ") + p.name;
  for (const auto& p : models::points::point_presets()) presets += ", " + p.name;
  CLI::App* sub = app.add_subcommand("train", "Train a model on a dataset folder (MeshCNN layout, or point clouds)");
  sub->add_option("--preset", opt->req.preset, "Configuration: " + presets)->required();
  sub->add_option("--data", opt->req.data_dir,
                  "Dataset root (<class>/{train,test}/<files>; for point models also <class>/<files> or "
                  "ModelNet's lists; or {train,test}/ + seg/)")
      ->required()
      ->check(CLI::ExistingDirectory);
  sub->add_option("--out", opt->req.out_path, "Best checkpoint; MODEL.last.safetensors, MODEL.metrics.jsonl and "
                                              "MODEL.curves.svg are written beside it")
      ->required();
  sub->add_option("--epochs", opt->epochs,
                  "Total epochs (default: the preset's schedule; MeshCNN runs a given number half at the initial "
                  "lr, half decaying to 0; point models: the schedule's length)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--decay-epochs", opt->decay_epochs,
                  "MeshCNN: of the epochs, how many decay the lr linearly to 0 (the reference's niter_decay; "
                  "default: half of --epochs, or the preset's)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--batch", opt->batch, "Meshes or clouds per batch")->check(CLI::PositiveNumber);
  sub->add_option("--lr", opt->lr, "Initial learning rate")->check(CLI::PositiveNumber);
  sub->add_option("--points", opt->points, "Point models: points per cloud")->check(CLI::PositiveNumber);
  sub->add_option("--k", opt->k, "Point models (DGCNN): neighbours per point, itself included")
      ->check(CLI::PositiveNumber);
  sub->add_option("--rotate", opt->rotate,
                  "Point models: rotation augmentation, replacing the preset's: none, up (about y) or so3 (any "
                  "rotation, for data without a common orientation)")
      ->check(CLI::IsMember({"none", "up", "so3"}));
  sub->add_flag("--normals", opt->normals,
                "Point models: each point's unit normal as three more input channels (a mesh's: the normal of the "
                "face the point was sampled on; a cloud's: the file's, which then must have them)");
  sub->add_option("--num-aug", opt->num_aug, "Cached augmented variants per training mesh")->check(CLI::PositiveNumber);
  sub->add_option("--flip-edges", opt->flip_edges, "MeshCNN augmentation: fraction of edges flipped (default: the preset's)")
      ->check(CLI::Range(0.0, 1.0));
  sub->add_option("--slide-verts", opt->slide_verts,
                  "MeshCNN augmentation: fraction of vertices slid along an edge (default: the preset's)")
      ->check(CLI::Range(0.0, 1.0));
  sub->add_flag("--scale-verts", opt->scale_verts, "MeshCNN augmentation: scale each axis by N(1, 0.1)");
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
  return {sub, [opt, sub, presets, &globals] {
            const bool point_model = models::points::is_point_preset(opt->req.preset);
            if (!point_model) {
              try {
                models::meshcnn::find_preset(opt->req.preset);
              } catch (const Error&) {
                throw Error("unknown preset '" + opt->req.preset + "' (known: " + presets + ")");
              }
            }
            const train::TrainSummary s = point_model ? train_point_model(*opt, *sub, globals.quiet)
                                                      : train_mesh_model(*opt, *sub, globals.quiet);
            print_summary(s, opt->req.preset, opt->req.out_path, opt->json);
          }};
}

}  // namespace geograd::cli
