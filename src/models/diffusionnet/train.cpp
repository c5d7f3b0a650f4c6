#include "geograd/models/diffusionnet/train.h"

#include <limits>

#include "geograd/core/error.h"
#include "geograd/core/random.h"
#include "geograd/models/diffusionnet/evaluate.h"
#include "geograd/models/diffusionnet/model_file.h"
#include "geograd/models/pointcloud/evaluate.h"
#include "geograd/models/pointcloud/train.h"
#include "geograd/ops/ops.h"
#include "geograd/optim/adam.h"

namespace geograd::models::diffusionnet {

const std::vector<OptionSpec>& train_options() {
  static const std::vector<OptionSpec> specs = {
      OptionSpec::text("input",
                       "DiffusionNet: per-vertex input, hks (16 heat kernel signatures, the preset's) or xyz "
                       "(positions, randomly rotated per step)",
                       {"xyz", "hks"}),
      OptionSpec::text("op-cache",
                       "DiffusionNet: the folder caching each mesh's operators (default: "
                       "<temp>/geograd-diffusionnet-operators)"),
  };
  return specs;
}

namespace {

class DiffusionNetTask : public train::Task {
 public:
  DiffusionNetTask(DiffusionNetModel& model, const std::vector<MeshExample>& train,
                   const std::vector<MeshExample>& test, const Recipe& recipe, uint64_t seed)
      : model_(model), train_(train), test_(test), recipe_(recipe), seed_(seed) {
    // The reference's smoothing (1 - s on the class, s / (n - 1) elsewhere) in torch's form.
    if (recipe.label_smoothing > 0)
      ce_.label_smoothing = pointcloud::torch_label_smoothing(recipe.label_smoothing,
                                                              static_cast<int>(model.config.net.out_channels));
  }

  int64_t num_train() const override { return static_cast<int64_t>(train_.size()); }

  train::StepResult train_batch(const std::vector<int64_t>& indices, int epoch) override {
    train::StepResult r;
    model_.net->train();
    for (int64_t i : indices) {
      const MeshExample& ex = train_[i];
      Rng rng(hash_draw(seed_ ^ 0xd1ffull, (static_cast<uint64_t>(epoch) << 32) ^ static_cast<uint64_t>(i)));
      const bool rotate = recipe_.rotate && model_.config.input == Input::Xyz;
      const Tensor logits =
          model_.net->forward(input_features(ex, model_.config, rotate ? &rng : nullptr), ex.operators, ex.face_index);
      const bool seg = model_.config.task == models::Task::Segmentation;
      const Tensor target = seg ? Tensor::from_vector(ex.face_labels, Shape{logits.size(0)})
                                : Tensor::from_vector(std::vector<int32_t>{ex.label}, Shape{1});
      const Tensor loss = cross_entropy(logits, target, ce_);
      loss.backward();
      const std::vector<int32_t> predicted = pointcloud::argmax_rows(logits);
      for (size_t k = 0; k < predicted.size(); ++k) r.correct += predicted[k] == target.data<int32_t>()[k];
      // A mesh counts once in the loss (the reference averages per mesh), its faces in the accuracy.
      r.loss_sum += loss.item() * static_cast<double>(predicted.size());
      r.count += static_cast<int64_t>(predicted.size());
    }
    return r;
  }

  std::map<std::string, double> evaluate() override {
    if (test_.empty()) return {};
    const EvalResult r = diffusionnet::evaluate(*model_.net, test_, model_.config);
    if (model_.config.task == models::Task::Segmentation) return {{"accuracy", r.accuracy}, {"face_accuracy", r.accuracy}};
    return {{"accuracy", r.accuracy}};
  }

  void save(const std::string& path, const std::map<std::string, std::string>& extra,
            const std::map<std::string, Tensor>& optimizer_state) override {
    save_model(path, model_, extra, optimizer_state);
  }

 private:
  DiffusionNetModel& model_;
  const std::vector<MeshExample>& train_;
  const std::vector<MeshExample>& test_;
  Recipe recipe_;
  uint64_t seed_;
  CrossEntropyOptions ce_;
};

}  // namespace

train::TrainSummary train_diffusionnet(const TrainRequest& req) {
  Preset preset = find_preset(req.preset);
  if (const auto input = req.text("input")) preset.config.input = parse_input(*input);
  if (req.epochs) {
    GEOGRAD_CHECK(*req.epochs >= 1, "--epochs must be positive, got ", *req.epochs);
    preset.recipe.epochs = *req.epochs;
  }
  if (req.lr) {
    GEOGRAD_CHECK(*req.lr > 0, "--lr must be positive, got ", *req.lr);
    preset.recipe.lr = *req.lr;
  }
  const Dataset train_list = list_split(preset.config, req.data_dir, "train");
  const Dataset test_list = list_split(preset.config, req.data_dir, "test");
  GEOGRAD_CHECK(!train_list.samples.empty(), req.data_dir, ": no training meshes found");
  GEOGRAD_CHECK(train_list.classes == test_list.classes, req.data_dir, ": the train and test splits have other classes");
  GEOGRAD_CHECK(train_list.num_classes() >= 2, req.data_dir, ": ", train_list.num_classes(),
                " class found, a model needs at least 2");

  DiffusionNetModel model;
  model.config = preset.config;
  model.config.net.in_channels = input_channels(model.config);
  model.config.net.out_channels = train_list.num_classes();
  model.class_names = train_list.classes;
  model.preset = preset.name;
  LoadOptions load;
  load.config = model.config;
  load.cache_dir = req.text("op-cache").value_or(default_cache_dir());
  const std::vector<MeshExample> train_set = load_split(train_list, load);
  const std::vector<MeshExample> test_set = load_split(test_list, load);

  manual_seed(req.seed);
  model.net = std::make_unique<DiffusionNet>(model.config.net);
  model.info.seed = req.seed;
  optim::AdamOptions adam;
  adam.lr = preset.recipe.lr;
  optim::Adam optimizer(model.net->parameters(), adam);
  optim::LrScheduler scheduler(optimizer, optim::step_lr(preset.recipe.decay_every, preset.recipe.decay_rate));
  train::TrainerOptions opt;
  if (!req.resume_path.empty()) {
    std::map<std::string, Tensor> optimizer_state;
    DiffusionNetModel resumed = load_model(req.resume_path, &optimizer_state);
    GEOGRAD_CHECK(to_json(resumed.config) == to_json(model.config) && resumed.class_names == model.class_names,
                  req.resume_path, " was trained with another configuration or classes than this run");
    train::resume(req.resume_path, resumed.info.extra, resumed.net->state(), optimizer_state, *model.net, optimizer,
                  scheduler, opt);
  }
  DiffusionNetTask task(model, train_set, test_set, preset.recipe, req.seed);
  opt.epochs = preset.recipe.epochs;
  if (req.stop_after) opt.stop_after = *req.stop_after;
  opt.batch_size = req.batch_size.value_or(1);
  opt.seed = req.seed;
  opt.out_path = req.out_path;
  opt.quiet = req.quiet;
  return train::fit(task, optimizer, scheduler, opt);
}

}  // namespace geograd::models::diffusionnet
