#include "geograd/models/meshgraph/train.h"

#include <limits>

#include "geograd/core/error.h"
#include "geograd/core/random.h"
#include "geograd/models/dataset.h"
#include "geograd/models/meshgraph/data.h"
#include "geograd/models/meshgraph/evaluate.h"
#include "geograd/models/meshgraph/model_file.h"
#include "geograd/models/pointcloud/train.h"
#include "geograd/ops/loss.h"
#include "geograd/optim/adam.h"

namespace geograd::models::meshgraph {

const std::vector<OptionSpec>& train_options() {
  static const std::vector<OptionSpec> specs = [] {
    // The point families' --rotate, the same flag with the same meaning.
    std::vector<OptionSpec> out;
    for (const OptionSpec& s : pointcloud::train_options())
      if (s.name == "rotate") out.push_back(s);
    out.push_back(OptionSpec::integer("width", "Mesh graph models: channels of every block", 1, 1 << 14));
    out.push_back(OptionSpec::integer("blocks", "Mesh graph models: residual graph-convolution blocks", 1, 256));
    return out;
  }();
  return specs;
}

MeshGraphPreset resolve_preset(const TrainRequest& req) {
  MeshGraphPreset p = find_meshgraph_preset(req.preset);
  auto positive = [](const auto& v, const char* flag) {
    GEOGRAD_CHECK(!v || (*v >= 1 && *v <= std::numeric_limits<int>::max()), flag, " must be a positive int, got ",
                  *v);
    return bool(v);
  };
  if (positive(req.epochs, "--epochs")) p.recipe.epochs = *req.epochs;
  if (positive(req.batch_size, "--batch")) p.recipe.batch_size = *req.batch_size;
  if (const auto w = req.integer("width"); positive(w, "--width")) p.config.width = static_cast<int>(*w);
  if (const auto b = req.integer("blocks"); positive(b, "--blocks")) p.config.blocks = static_cast<int>(*b);
  if (const auto r = req.text("rotate")) p.recipe.rotation = pointcloud::parse_rotation(*r);
  if (req.lr) {
    GEOGRAD_CHECK(*req.lr > 0, "--lr must be positive, got ", *req.lr);
    p.recipe.lr = *req.lr;
  }
  GEOGRAD_CHECK(!uses_attention(p.config) || p.config.width % p.config.heads == 0, "--width ", p.config.width,
                " must be a multiple of the ", p.config.heads, " attention heads");
  return p;
}

namespace {

class MeshGraphTask : public train::Task {
 public:
  MeshGraphTask(MeshGraphModel& model, const std::vector<MeshGraphExample>& train,
                const std::vector<MeshGraphExample>& test, const MeshGraphRecipe& recipe, uint64_t seed)
      : model_(model), train_(train), test_(test), recipe_(recipe), seed_(seed) {
    ce_.ignore_index = -1;
  }

  int64_t num_train() const override { return static_cast<int64_t>(train_.size()); }

  train::StepResult train_batch(const std::vector<int64_t>& idx, int epoch) override {
    std::vector<const MeshGraphExample*> examples;
    for (int64_t i : idx) examples.push_back(&train_[i]);
    const GraphBatch batch = make_graph_batch(examples, recipe_.rotation, seed_, epoch, idx);
    model_.net->train();
    const Tensor logits = model_.net->forward(batch.input);
    Tensor loss = cross_entropy(logits, batch.targets, ce_);
    loss.backward();
    const int64_t N = logits.size(0), C = logits.size(1);
    const float* l = logits.data<float>();
    const int32_t* t = batch.targets.data<int32_t>();
    train::StepResult r;
    for (int64_t v = 0; v < N; ++v) {
      if (t[v] < 0) continue;
      ++r.count;
      r.correct += std::max_element(l + v * C, l + (v + 1) * C) - (l + v * C) == t[v];
    }
    r.loss_sum = loss.item() * static_cast<double>(r.count);
    return r;
  }

  std::map<std::string, double> evaluate() override {
    if (test_.empty()) return {};
    const MeshGraphEvalResult r = meshgraph::evaluate(*model_.net, test_, recipe_.batch_size);
    return {{"accuracy", r.face_accuracy}, {"face_accuracy", r.face_accuracy}, {"vertex_accuracy", r.vertex_accuracy}};
  }

  void save(const std::string& path, const std::map<std::string, std::string>& extra,
            const std::map<std::string, Tensor>& optimizer_state) override {
    save_meshgraph_model(path, model_, extra, optimizer_state);
  }

 private:
  MeshGraphModel& model_;
  const std::vector<MeshGraphExample>& train_;
  const std::vector<MeshGraphExample>& test_;
  MeshGraphRecipe recipe_;
  uint64_t seed_;
  CrossEntropyOptions ce_;
};

}  // namespace

train::TrainSummary train_meshgraph(const TrainRequest& req) {
  const MeshGraphPreset preset = resolve_preset(req);
  MeshGraphModel model;
  model.config = preset.config;
  model.preset = preset.name;
  const Dataset train_list = list_segmentation(req.data_dir, "train");
  const Dataset test_list = list_segmentation(req.data_dir, "test");
  GEOGRAD_CHECK(!train_list.samples.empty(), req.data_dir, ": no training meshes found (train/*.obj)");
  model.config.num_classes = static_cast<int>(train_list.num_classes());
  GEOGRAD_CHECK(model.config.num_classes >= 2, req.data_dir, ": ", model.config.num_classes,
                " class found, a model needs at least 2");
  model.class_names = train_list.classes;
  const std::vector<MeshGraphExample> train_set = load_graph_split(train_list, model.config);
  const std::vector<MeshGraphExample> test_set = load_graph_split(test_list, model.config);

  manual_seed(req.seed);
  model.net = std::make_unique<VertexSegmenter>(model.config);
  model.info.seed = req.seed;
  optim::AdamOptions adam;
  adam.lr = preset.recipe.lr, adam.weight_decay = preset.recipe.weight_decay;
  optim::Adam optimizer(model.net->parameters(), adam);
  optim::LrScheduler scheduler(optimizer, optim::step_lr(preset.recipe.step_size, preset.recipe.gamma));
  train::TrainerOptions opt;
  if (!req.resume_path.empty()) {
    std::map<std::string, Tensor> optimizer_state;
    const MeshGraphModel resumed = load_meshgraph_model(req.resume_path, &optimizer_state);
    GEOGRAD_CHECK(to_json(resumed.config) == to_json(model.config) && resumed.class_names == model.class_names,
                  req.resume_path, " was trained with another configuration or classes than this run");
    train::resume(req.resume_path, resumed.info.extra, resumed.net->state(), optimizer_state, *model.net, optimizer,
                  scheduler, opt);
  }
  MeshGraphTask task(model, train_set, test_set, preset.recipe, req.seed);
  opt.epochs = preset.recipe.epochs;
  if (req.stop_after) opt.stop_after = *req.stop_after;
  opt.batch_size = preset.recipe.batch_size;
  opt.seed = req.seed;
  opt.out_path = req.out_path;
  opt.quiet = req.quiet;
  return train::fit(task, optimizer, scheduler, opt);
}

}  // namespace geograd::models::meshgraph
