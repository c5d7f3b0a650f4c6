// geograd train --preset NAME --data DIR --out MODEL.safetensors [overrides]
// Trains a model from a preset on a dataset folder, with progress on stderr and a
// summary on stdout (--json for JSON). The preset picks the model family
// (models/family.h); each family adds its own flags, which other families'
// presets refuse.
#include <limits>
#include <memory>
#include <ostream>

#include "cli.h"
#include "geograd/models/family.h"

namespace geograd::cli {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Where CLI11 parses one family option into; copied into the request if given.
struct FamilyFlag {
  models::OptionSpec spec;
  CLI::Option* option = nullptr;
  bool flag = false;
  int64_t integer = 0;
  double real = 0;
  std::string text;
  std::vector<int64_t> integers;

  models::OptionValue value() const {
    switch (spec.kind) {
      case models::OptionSpec::Kind::Flag: return flag;
      case models::OptionSpec::Kind::Integer: return integer;
      case models::OptionSpec::Kind::Real: return real;
      case models::OptionSpec::Kind::Text: return text;
      case models::OptionSpec::Kind::Integers: return integers;
    }
    return flag;
  }
};

CLI::Validator range_of(const models::OptionSpec& spec) { return number_in(spec.min, spec.max); }

void add_family_flag(CLI::App& sub, FamilyFlag& f) {
  using Kind = models::OptionSpec::Kind;
  const std::string name = "--" + f.spec.name;
  switch (f.spec.kind) {
    case Kind::Flag: f.option = sub.add_flag(name, f.flag, f.spec.help); break;
    case Kind::Integer: f.option = sub.add_option(name, f.integer, f.spec.help)->check(range_of(f.spec)); break;
    case Kind::Real:
      f.option = sub.add_option(name, f.real, f.spec.help)->check(range_of(f.spec));
      break;
    case Kind::Text:
      f.option = sub.add_option(name, f.text, f.spec.help);
      if (!f.spec.choices.empty()) f.option->check(CLI::IsMember(f.spec.choices));
      break;
    case Kind::Integers:
      f.option = sub.add_option(name, f.integers, f.spec.help)
                     ->expected(1, f.spec.max_count)
                     ->check(range_of(f.spec));
      break;
  }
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
  struct Options {
    models::TrainRequest req;
    int epochs = 0, batch = 0, stop_after = 0;
    double lr = 0;
    bool json = false;
    std::vector<FamilyFlag> family_flags;
  };
  auto opt = std::make_shared<Options>();
  std::string presets;
  for (const models::Family* f : models::families())
    for (const models::PresetInfo& p : f->presets) presets += (presets.empty() ? "" : ", ") + p.name;
  CLI::App* sub = app.add_subcommand("train", "Train a model on a dataset folder (MeshCNN layout, or point clouds)");
  sub->add_option("--preset", opt->req.preset, "Configuration: " + presets)->required();
  sub->add_option("--data", opt->req.data_dir,
                  "Dataset root (<class>/{train,test}/<files>; for point models also <class>/<files> or "
                  "ModelNet's lists; or {train,test}/ + seg/)")
      ->required()
      ->check(CLI::ExistingDirectory);
  sub->add_option("--out", opt->req.out_path, "Best checkpoint; MODEL.last.safetensors, MODEL.metrics.jsonl and "
                                              "MODEL.curves.svg are written beside it")
      ->required()
      ->check(output_named(".safetensors"));
  sub->add_option("--epochs", opt->epochs,
                  "Total epochs (default: the preset's schedule; MeshCNN runs a given number half at the initial "
                  "lr, half decaying to 0; point models: the schedule's length)")
      ->check(number_in(1, kInf));
  sub->add_option("--batch", opt->batch, "Meshes or clouds per batch")->check(number_in(1, kInf));
  sub->add_option("--lr", opt->lr, "Initial learning rate")->check(positive_number());
  sub->add_option("--seed", opt->req.seed, "Seed of every random choice (same seed + threads = same model)")
      ->check(seed_value());
  sub->add_option("--resume", opt->req.resume_path, "Continue from a MODEL.last.safetensors")
      ->check(CLI::ExistingFile);
  sub->add_option("--stop-after", opt->stop_after, "End after this epoch of the schedule (continue with --resume)")
      ->check(number_in(1, kInf));
  // Each family's flags, once per name (families may share one).
  for (const models::Family* f : models::families())
    for (const models::OptionSpec& spec : f->train_options) {
      bool known = false;
      for (const FamilyFlag& g : opt->family_flags) known = known || g.spec.name == spec.name;
      if (known) continue;
      opt->family_flags.emplace_back();
      opt->family_flags.back().spec = spec;
    }
  for (FamilyFlag& f : opt->family_flags) add_family_flag(*sub, f);
  sub->add_flag("--json", opt->json, "Print the summary as JSON");
  return {sub, [opt, sub, &globals] {
            models::TrainRequest req = opt->req;
            if (opt->epochs) req.epochs = opt->epochs;
            if (opt->batch) req.batch_size = opt->batch;
            if (sub->count("--lr")) req.lr = opt->lr;
            if (opt->stop_after) req.stop_after = opt->stop_after;
            req.quiet = globals.quiet;
            // A run resumes from MODEL.last.safetensors and rewrites it; nothing else may be its input.
            if (!req.resume_path.empty())
              for (const std::string& f : {req.out_path, train::metrics_path(req.out_path), train::curves_path(req.out_path)})
                check_not_input(f, {req.resume_path});
            for (const FamilyFlag& f : opt->family_flags)
              if (f.option->count() > 0) req.options[f.spec.name] = f.value();
            print_summary(models::train_model(req), req.preset, req.out_path, opt->json);
          }};
}

}  // namespace geograd::cli
