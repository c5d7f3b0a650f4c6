#include "geograd/models/meshcnn/train.h"

#include <cstdio>
#include <filesystem>

#include "geograd/core/parallel.h"
#include "geograd/models/meshcnn/evaluate.h"
#include "geograd/models/meshcnn/model_file.h"
#include "geograd/ops/ops.h"
#include "geograd/optim/adam.h"

namespace geograd::models::meshcnn {

namespace {

class MeshCnnTask : public train::Task {
 public:
  MeshCnnTask(MeshModel& model, MeshSplit& train, MeshSplit& test, const TrainRecipe& recipe, uint64_t seed,
              bool fresh)
      : model_(model), train_(train), test_(test), recipe_(recipe), seed_(seed), fresh_(fresh) {}

  int64_t num_train() const override { return train_.size(); }

  train::StepResult train_batch(const std::vector<int64_t>& idx, int epoch) override {
    const NetConfig& c = model_.net->config();
    std::vector<const MeshInput*> inputs(idx.size());
    parallel_for(static_cast<int64_t>(idx.size()), 1, [&](int64_t b, int64_t e) {
      for (int64_t i = b; i < e; ++i) inputs[i] = &train_.training_variant(idx[i], epoch, recipe_, seed_, fresh_);
    });
    const MeshBatch batch = make_batch(inputs, c.ninput_edges);
    const Tensor target = targets(idx);
    model_.net->train();
    const Tensor logits = model_.net->forward(batch.x, batch.meshes);
    CrossEntropyOptions ce;
    ce.ignore_index = -1;
    const Tensor loss = cross_entropy(logits, target, ce);
    loss.backward();
    return tally(logits, target, loss.item());
  }

  std::map<std::string, double> evaluate() override {
    const EvalResult r = meshcnn::evaluate(*model_.net, test_, recipe_.batch_size);
    if (model_.net->config().task == models::Task::Classification) return {{"accuracy", r.accuracy}};
    return {{"accuracy", r.accuracy}, {"edge_accuracy", r.edge_accuracy}, {"face_accuracy", r.face_accuracy}};
  }

  void save(const std::string& path, const std::map<std::string, std::string>& extra,
            const std::map<std::string, Tensor>& optimizer_state) override {
    save_model(path, model_, extra, optimizer_state);
  }

 private:
  // (B) class ids, or (B, ninput_edges) edge labels with -1 on padding.
  Tensor targets(const std::vector<int64_t>& idx) const {
    const NetConfig& c = model_.net->config();
    const int64_t B = static_cast<int64_t>(idx.size());
    if (c.task == models::Task::Classification) {
      Tensor t = Tensor::empty({B}, DType::I32);
      for (int64_t b = 0; b < B; ++b) t.data<int32_t>()[b] = train_[idx[b]].label;
      return t;
    }
    Tensor t = Tensor::full({B, c.ninput_edges}, -1, DType::I32);
    for (int64_t b = 0; b < B; ++b) {
      const std::vector<int32_t>& l = train_[idx[b]].edge_labels;
      std::copy(l.begin(), l.end(), t.data<int32_t>() + b * c.ninput_edges);
    }
    return t;
  }

  // Loss sum and correct count over the labelled rows (meshes or edges).
  static train::StepResult tally(const Tensor& logits, const Tensor& target, double mean_loss) {
    const int64_t C = logits.size(-1), rows = logits.numel() / C;
    const float* p = logits.data<float>();
    const int32_t* t = target.data<int32_t>();
    train::StepResult r;
    for (int64_t i = 0; i < rows; ++i) {
      if (t[i] < 0) continue;
      ++r.count;
      r.correct += std::max_element(p + i * C, p + (i + 1) * C) - (p + i * C) == t[i];
    }
    r.loss_sum = mean_loss * r.count;
    return r;
  }

  MeshModel& model_;
  MeshSplit& train_;
  MeshSplit& test_;
  TrainRecipe recipe_;
  uint64_t seed_;
  bool fresh_;
};
}  // namespace

const std::vector<models::OptionSpec>& train_options() {
  using Spec = models::OptionSpec;
  static const std::vector<Spec> specs = {
      Spec::integer("decay-epochs",
                    "MeshCNN: of the epochs, how many decay the lr linearly to 0 (the reference's niter_decay; "
                    "default: half of --epochs, or the preset's)",
                    0),
      Spec::integer("num-aug", "MeshCNN: cached augmented variants per training mesh", 1),
      Spec::real("flip-edges", "MeshCNN augmentation: fraction of edges flipped (default: the preset's)", 0, 1),
      Spec::real("slide-verts", "MeshCNN augmentation: fraction of vertices slid along an edge (default: the preset's)",
                 0, 1),
      Spec::flag("scale-verts", "MeshCNN augmentation: scale each axis by N(1, 0.1)"),
      Spec::integers("ncf", "MeshCNN: channels per level (default: the preset's)", 1),
      Spec::integers("pool-res", "MeshCNN: edges after each pool (default: the preset's)", 1),
      Spec::integer("resblocks", "MeshCNN: residual blocks per level (default: the preset's)", 0),
      Spec::flag("fresh-augment", "MeshCNN: draw a new augmentation every epoch instead"),
      Spec::text("features", "MeshCNN edge features: parity (as the reference) or exact", {"parity", "exact"}),
      Spec::text("pool", "MeshCNN pooling rules: parity (as the reference) or exact", {"parity", "exact"}),
      Spec::text("cache", "MeshCNN: where packed soft labels are unpacked (default: beside --out)"),
  };
  return specs;
}

train::TrainSummary train_meshcnn(const models::TrainRequest& req) {
  const Preset& preset = find_preset(req.preset);
  NetConfig net = preset.net;
  net.feature_mode = mesh::parse_feature_mode(req.text("features").value_or("parity"));
  net.pool_mode = req.text("pool").value_or("parity") == "exact" ? mesh::PoolMode::exact : mesh::PoolMode::parity;
  if (const std::vector<int64_t> ncf = req.integers("ncf"); !ncf.empty()) net.ncf = ncf;
  if (const std::vector<int64_t> res = req.integers("pool-res"); !res.empty()) net.pool_res = res;
  if (const auto blocks = req.integer("resblocks")) net.resblocks = static_cast<int>(*blocks);
  if (net.norm == NormKind::Group)
    for (int64_t ch : net.ncf)
      GEOGRAD_CHECK(ch % net.num_groups == 0, "--ncf ", ch, " is not a multiple of the ", net.num_groups,
                    " groups of the group norm");
  TrainRecipe recipe = preset.recipe;
  const std::optional<int64_t> decay_epochs = req.integer("decay-epochs");
  if (req.epochs || decay_epochs) {
    const int total = req.epochs.value_or(recipe.epochs());
    GEOGRAD_CHECK(total >= 1, "--epochs must be at least 1");
    const int64_t decay = decay_epochs.value_or(total / 2);
    GEOGRAD_CHECK(decay >= 0 && decay < total, "--decay-epochs ", decay, " must be at least 0 and below the ", total,
                  " epochs of the schedule");
    recipe.niter = total - static_cast<int>(decay);
    recipe.niter_decay = static_cast<int>(decay);
  }
  if (req.batch_size) recipe.batch_size = *req.batch_size;
  if (req.lr) recipe.lr = *req.lr;
  if (const auto n = req.integer("num-aug")) recipe.num_aug = static_cast<int>(*n);
  if (const auto p = req.real("flip-edges")) recipe.augment.flip_edges = *p;
  if (const auto p = req.real("slide-verts")) recipe.augment.slide_verts = *p;
  if (req.flag("scale-verts")) recipe.augment.scale_verts = true;
  for (const double p : {recipe.augment.flip_edges, recipe.augment.slide_verts})
    GEOGRAD_CHECK(p >= 0 && p <= 1, "augmentation fractions (--flip-edges, --slide-verts) lie in [0, 1], not ", p);
  const bool fresh_augment = req.flag("fresh-augment");
  const std::string cache_dir = req.text("cache")   ? *req.text("cache")
                                : req.out_path.empty() ? std::filesystem::temp_directory_path().string()
                                                       : std::filesystem::absolute(req.out_path).parent_path().string();

  const Dataset train_list = list_split(net, req.data_dir, "train", cache_dir);
  const Dataset test_list = list_split(net, req.data_dir, "test", cache_dir);
  GEOGRAD_CHECK(!train_list.samples.empty(), req.data_dir, ": no training meshes found");
  net.nclasses = train_list.num_classes();

  MeshModel model;
  model.class_names = train_list.classes;
  MeshSplit train_split(train_list, net);
  model.stats = train_split.stats();
  manual_seed(req.seed);
  model.net = make_network(net);
  model.info.seed = req.seed;
  MeshSplit test_split(test_list, net, model.stats);
  if (!req.quiet)
    for (const MeshSplit* split : {&train_split, &test_split})
      if (const std::string repairs = split->repair_summary(); !repairs.empty())
        std::fprintf(stderr, "geograd: warning: %s\n", repairs.c_str());

  optim::AdamOptions adam;
  adam.lr = recipe.lr;
  optim::Adam optimizer(model.net->parameters(), adam);
  optim::LrScheduler scheduler(optimizer, optim::meshcnn_linear_decay(recipe.niter, recipe.niter_decay));
  train::TrainerOptions opt;
  if (!req.resume_path.empty()) {
    std::map<std::string, Tensor> optimizer_state;
    MeshModel resumed = load_model(req.resume_path, &optimizer_state);
    GEOGRAD_CHECK(to_json(resumed.net->config()) == to_json(net), req.resume_path,
                  " was trained with another configuration than this run");
    train::resume(req.resume_path, resumed.info.extra, resumed.net->state(), optimizer_state, *model.net, optimizer,
                  scheduler, opt);
  }

  MeshCnnTask task(model, train_split, test_split, recipe, req.seed, fresh_augment);
  opt.epochs = recipe.epochs();
  if (req.stop_after) opt.stop_after = *req.stop_after;
  if (!fresh_augment)
    train_split.build_variants(recipe, req.seed, static_cast<int>(scheduler.epoch()) + 1, opt.last_epoch());
  opt.batch_size = recipe.batch_size;
  opt.seed = req.seed;
  opt.out_path = req.out_path;
  opt.quiet = req.quiet;
  return train::fit(task, optimizer, scheduler, opt);
}

}  // namespace geograd::models::meshcnn
