#include "geograd/models/pointcloud/train.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "geograd/core/error.h"
#include "geograd/core/random.h"
#include "geograd/models/pointnet/set_abstraction.h"
#include "geograd/models/pointcloud/config_json.h"
#include "geograd/models/pointcloud/data.h"
#include "geograd/models/pointcloud/evaluate.h"
#include "geograd/models/pointcloud/model_file.h"
#include "geograd/nn/init.h"
#include "geograd/nn/linear.h"
#include "geograd/nn/norm.h"
#include "geograd/ops/ops.h"
#include "geograd/optim/adam.h"
#include "geograd/optim/sgd.h"

namespace geograd::models::pointcloud {

double torch_label_smoothing(double eps, int num_classes) {
  GEOGRAD_CHECK(num_classes >= 2, "label smoothing needs at least 2 classes");
  return eps * num_classes / (num_classes - 1.0);
}

const std::vector<models::OptionSpec>& train_options() {
  using Spec = models::OptionSpec;
  static const std::vector<Spec> specs = {
      Spec::integer("points", "Point models: points per cloud", 1),
      Spec::integer("k", "Point models (DGCNN): neighbours per point, itself included", 1),
      Spec::text("rotate",
                 "Point and mesh-graph models: rotation augmentation, replacing the preset's: none, up (about y) or "
                 "so3 (any rotation, for data without a common orientation)",
                 {"none", "up", "so3"}),
      Spec::flag("normals",
                 "Point models: each point's unit normal as three more input channels (a mesh's: the normal of the "
                 "face the point was sampled on; a cloud's: the file's, which then must have them)"),
  };
  return specs;
}

PointPreset resolve_preset(const models::TrainRequest& req) {
  PointPreset p = find_point_preset(req.preset);
  auto positive = [](const std::optional<int64_t>& v, const char* flag) {
    GEOGRAD_CHECK(!v || (*v >= 1 && *v <= std::numeric_limits<int>::max()), flag, " must be a positive int, got ",
                  *v);
    return bool(v);
  };
  if (positive(req.epochs, "--epochs")) p.recipe.epochs = *req.epochs;
  if (positive(req.batch_size, "--batch")) p.recipe.batch_size = *req.batch_size;
  if (const auto n = req.integer("points"); positive(n, "--points")) p.config.num_points = static_cast<int>(*n);
  if (const auto k = req.integer("k"); positive(k, "--k")) p.config.k = static_cast<int>(*k);
  if (const auto r = req.text("rotate")) p.recipe.augment.rotation = parse_rotation(*r);
  if (req.flag("normals")) p.config.input_features = 3;
  if (req.lr) {
    GEOGRAD_CHECK(*req.lr > 0, "--lr must be positive, got ", *req.lr);
    p.recipe.lr = *req.lr;
  }
  GEOGRAD_CHECK(p.config.k <= p.config.num_points, "k = ", p.config.k, " neighbours need at least as many points, got ",
                p.config.num_points, " (--points)");
  return p;
}

double bn_momentum_at(const PointRecipe& r, int epoch) {
  return std::max(r.bn_momentum * std::pow(r.bn_momentum_gamma, epoch / r.step_size), r.bn_momentum_floor);
}

namespace {

void set_bn_momentum(nn::Module& net, double momentum) {
  net.apply([momentum](nn::Module& m) {
    if (auto* bn = dynamic_cast<nn::BatchNorm*>(&m)) bn->options.momentum = momentum;
  });
}

void xavier_set_abstractions(nn::Module& net) {
  net.apply([](nn::Module& m) {
    auto* group = dynamic_cast<pointnet::GroupMlp*>(&m);
    if (!group) return;
    group->apply([](nn::Module& layer) {
      auto* linear = dynamic_cast<nn::Linear*>(&layer);
      if (!linear) return;
      nn::init::xavier_normal(linear->weight);
      if (linear->bias.defined()) nn::init::zeros(linear->bias);
    });
  });
}

class PointTask : public train::Task {
 public:
  PointTask(PointModel& model, const std::vector<PointExample>& train, const std::vector<PointExample>& test,
            const PointRecipe& recipe, uint64_t seed)
      : model_(model), train_(train), test_(test), recipe_(recipe), seed_(seed) {
    ce_.label_smoothing =
        recipe.label_smoothing > 0 ? torch_label_smoothing(recipe.label_smoothing, model.config.num_classes) : 0.0;
  }

  int64_t num_train() const override { return static_cast<int64_t>(train_.size()); }

  train::StepResult train_batch(const std::vector<int64_t>& idx, int epoch) override {
    if (idx.size() < 2) return {};
    std::vector<const PointExample*> examples;
    for (int64_t i : idx) examples.push_back(&train_[i]);
    const Batch batch = make_batch(examples, model_.config, &recipe_.augment, seed_, epoch, idx);
    if (recipe_.bn_momentum_gamma != 1 && epoch != momentum_epoch_) {
      set_bn_momentum(*model_.net, bn_momentum_at(recipe_, epoch - 1));
      momentum_epoch_ = epoch;
    }
    model_.net->train();
    const Tensor logits = model_.net->forward(batch.input);
    Tensor loss = cross_entropy(logits, batch.targets, ce_);
    const Tensor aux = model_.net->auxiliary_loss();
    if (aux.defined()) loss = loss + aux;
    loss.backward();
    const std::vector<int32_t> predicted = argmax_rows(logits);
    const int32_t* t = batch.targets.data<int32_t>();
    train::StepResult r;
    r.count = static_cast<int64_t>(predicted.size());
    for (int64_t i = 0; i < r.count; ++i) r.correct += predicted[i] == t[i];
    r.loss_sum = loss.item() * static_cast<double>(r.count);
    return r;
  }

  std::map<std::string, double> evaluate() override {
    if (test_.empty()) return {};
    const PointEvalResult r = pointcloud::evaluate(*model_.net, test_, model_.config, recipe_.batch_size);
    if (model_.config.task == models::Task::Segmentation) {
      std::map<std::string, double> m{{"accuracy", r.accuracy}, {"miou", r.miou}};
      if (r.has_faces) m["face_accuracy"] = r.face_accuracy;
      return m;
    }
    return {{"accuracy", r.accuracy}, {"mean_class_accuracy", r.mean_class_accuracy}};
  }

  void save(const std::string& path, const std::map<std::string, std::string>& extra,
            const std::map<std::string, Tensor>& optimizer_state) override {
    save_point_model(path, model_, extra, optimizer_state);
  }

 private:
  PointModel& model_;
  const std::vector<PointExample>& train_;
  const std::vector<PointExample>& test_;
  PointRecipe recipe_;
  uint64_t seed_;
  CrossEntropyOptions ce_;
  int momentum_epoch_ = 0;  // the epoch whose BatchNorm momentum the layers hold (0: none set yet)
};

std::unique_ptr<optim::Optimizer> make_optimizer(const PointRecipe& r, std::vector<Tensor> params) {
  if (r.optimizer == "sgd") {
    optim::SGDOptions o;
    o.lr = r.lr, o.momentum = r.momentum, o.weight_decay = r.weight_decay;
    return std::make_unique<optim::SGD>(std::move(params), o);
  }
  GEOGRAD_CHECK(r.optimizer == "adam", "unknown optimiser '", r.optimizer, "' (sgd or adam)");
  optim::AdamOptions o;
  o.lr = r.lr, o.weight_decay = r.weight_decay;
  return std::make_unique<optim::Adam>(std::move(params), o);
}

optim::Schedule make_schedule(const PointRecipe& r) {
  if (r.schedule == "cosine") return optim::cosine_annealing(r.epochs, r.eta_min);
  GEOGRAD_CHECK(r.schedule == "step", "unknown schedule '", r.schedule, "' (cosine or step)");
  const optim::Schedule step = optim::step_lr(r.step_size, r.gamma);
  const double floor = r.lr_floor;
  return [step, floor](double base, int64_t epoch) { return std::max(step(base, epoch), floor); };
}

}  // namespace

train::TrainSummary train_points(const models::TrainRequest& req, const NetworkBuilder& build) {
  const PointPreset preset = resolve_preset(req);
  PointModel model;
  model.config = preset.config;
  model.preset = preset.name;
  const Dataset train_list = list_point_split(req.data_dir, "train", model.config.task);
  const Dataset test_list = list_point_split(req.data_dir, "test", model.config.task);
  GEOGRAD_CHECK(!train_list.samples.empty(), req.data_dir, ": no training files found");
  GEOGRAD_CHECK(train_list.classes == test_list.classes, req.data_dir, ": the train and test splits have other classes");
  model.config.num_classes = static_cast<int>(train_list.num_classes());
  GEOGRAD_CHECK(model.config.num_classes >= 2, req.data_dir, ": ", model.config.num_classes,
                " class found, a model needs at least 2");
  model.class_names = train_list.classes;

  CloudOptions cloud;
  cloud.num_points = model.config.num_points;
  cloud.k = model.config.k;
  cloud.seed = req.seed;
  cloud.need_normals = model.config.input_features == 3;
  std::vector<PointExample> train_set = load_split(train_list, model.config.task, cloud);
  for (PointExample& ex : train_set) ex.face_centroids = {}, ex.face_labels = {};  // only test clouds are scored per face
  const std::vector<PointExample> test_set = load_split(test_list, model.config.task, cloud);

  manual_seed(req.seed);
  model.net = build(model.config);
  if (preset.recipe.xavier_set_abstractions) xavier_set_abstractions(*model.net);
  model.info.seed = req.seed;
  std::unique_ptr<optim::Optimizer> optimizer = make_optimizer(preset.recipe, model.net->parameters());
  optim::LrScheduler scheduler(*optimizer, make_schedule(preset.recipe));
  train::TrainerOptions opt;
  if (!req.resume_path.empty()) {
    std::map<std::string, Tensor> optimizer_state;
    PointModel resumed = load_point_model(req.resume_path, &optimizer_state, build);
    GEOGRAD_CHECK(to_json(resumed.config) == to_json(model.config) && resumed.class_names == model.class_names,
                  req.resume_path, " was trained with another configuration or classes than this run");
    train::resume(req.resume_path, resumed.info.extra, resumed.net->state(), optimizer_state, *model.net, *optimizer,
                  scheduler, opt);
  }

  PointTask task(model, train_set, test_set, preset.recipe, req.seed);
  opt.epochs = preset.recipe.epochs;
  if (req.stop_after) opt.stop_after = *req.stop_after;
  opt.batch_size = preset.recipe.batch_size;
  opt.drop_last = true;  // as every reference's loader
  opt.seed = req.seed;
  opt.out_path = req.out_path;
  opt.quiet = req.quiet;
  return train::fit(task, *optimizer, scheduler, opt);
}

}  // namespace geograd::models::pointcloud
