// MeshCNN workloads on real meshes, the configurations the reference is timed
// with (bench/peer/bench_meshcnn_ref.py runs the reference on the same meshes):
//   cls: shrec_16 preset (750 edges, batch 16);  seg: human_seg preset (2280, batch 12)
//   train step = forward + backward + Adam; inference = forward under NoGradGuard;
//   prep = read + edge table + features + normalisation, per mesh.
// Meshes: by default real ones from ../shared/data (shrec_16 with the shrec_16
// preset, human_seg); with GEOGRAD_MESHCNN_BENCH_DATA=DIR the synthetic sets the
// peer script times the reference on (DIR/cubes_syn with the cubes preset,
// DIR/seg_syn), so both sides run on the same meshes (bench/run_meshcnn_bench.sh).
#include <cstdlib>
#include <memory>

#include "bench_util.h"
#include "geograd/autograd/grad_mode.h"
#include "geograd/models/meshcnn/data.h"
#include "geograd/models/meshcnn/networks.h"
#include "geograd/ops/ops.h"
#include "geograd/optim/adam.h"

namespace {

using namespace geograd;
using namespace geograd::models::meshcnn;

struct Workload {
  NetConfig net;
  TrainRecipe recipe;
  std::vector<std::string> paths;
  mesh::FeatureStats stats;
  std::vector<MeshInput> inputs;
  std::vector<int32_t> labels;  // classification: class ids; segmentation: B x ninput edge labels

  Workload(const std::string& preset, const std::string& root, int batch) {
    const Preset& p = find_preset(preset);
    net = p.net;
    recipe = p.recipe;
    const models::Dataset d = net.task == models::Task::Classification ? models::list_classification(root, "train")
                                                                    : models::list_segmentation(root, "train");
    net.nclasses = d.num_classes();
    for (int i = 0; i < batch; ++i) paths.push_back(d.samples[i * (d.samples.size() / batch)].path);
    stats = mesh::compute_feature_stats(paths, net.ninput_edges, net.feature_mode);
    for (const std::string& path : paths) inputs.push_back(prepare_input(path, net, stats));
    for (int i = 0; i < batch; ++i) {
      if (net.task == models::Task::Classification) {
        labels.push_back(i % net.nclasses);
        continue;
      }
      for (int64_t e = 0; e < net.ninput_edges; ++e)
        labels.push_back(e < inputs[i].num_edges ? static_cast<int32_t>((e / 97) % net.nclasses) : -1);
    }
  }
  MeshBatch batch() const {
    std::vector<const MeshInput*> p;
    for (const MeshInput& in : inputs) p.push_back(&in);
    return make_batch(p, net.ninput_edges);
  }
  Tensor target() const {
    const int64_t B = static_cast<int64_t>(inputs.size());
    return net.task == models::Task::Classification ? Tensor::from_vector(labels, {B})
                                                : Tensor::from_vector(labels, {B, net.ninput_edges});
  }
};

const char* peer_data() { return std::getenv("GEOGRAD_MESHCNN_BENCH_DATA"); }

Workload& cls() {
  static Workload w = peer_data() ? Workload("cubes", std::string(peer_data()) + "/cubes_syn", 16)
                                  : Workload("shrec_16", std::string(GEOGRAD_SHARED_DATA) + "/shrec_16", 16);
  return w;
}
Workload& seg() {
  static Workload w = peer_data() ? Workload("human_seg", std::string(peer_data()) + "/seg_syn", 12)
                                  : Workload("human_seg", std::string(GEOGRAD_SHARED_DATA) + "/human_seg", 12);
  return w;
}

void train_step(benchmark::State& state, Workload& w) {
  manual_seed(0);
  auto net = make_network(w.net);
  optim::AdamOptions ao;
  ao.lr = w.recipe.lr;
  optim::Adam adam(net->parameters(), ao);
  const MeshBatch batch = w.batch();
  const Tensor target = w.target();
  CrossEntropyOptions ce;
  ce.ignore_index = -1;
  auto step = [&] {
    adam.zero_grad();
    const Tensor loss = cross_entropy(net->forward(batch.x, batch.meshes), target, ce);
    loss.backward();
    adam.step();
    return loss.item();
  };
  step();
  const bench::NoiseProbe probe;
  for (auto _ : state) benchmark::DoNotOptimize(step());
  bench::report_common(state, probe);
  state.counters["meshes"] = static_cast<double>(w.inputs.size());
}

void inference(benchmark::State& state, Workload& w) {
  manual_seed(0);
  auto net = make_network(w.net);
  net->eval();
  const MeshBatch batch = w.batch();
  NoGradGuard no_grad;
  net->forward(batch.x, batch.meshes);
  const bench::NoiseProbe probe;
  for (auto _ : state) benchmark::DoNotOptimize(net->forward(batch.x, batch.meshes));
  bench::report_common(state, probe);
  state.counters["meshes"] = static_cast<double>(w.inputs.size());  // per-mesh time = real time / meshes
}

void prep(benchmark::State& state, Workload& w) {
  size_t i = 0;
  const bench::NoiseProbe probe;
  for (auto _ : state) benchmark::DoNotOptimize(prepare_input(w.paths[i++ % w.paths.size()], w.net, w.stats));
  bench::report_common(state, probe);
}

void BM_meshcnn_cls_train_step(benchmark::State& s) { train_step(s, cls()); }
void BM_meshcnn_seg_train_step(benchmark::State& s) { train_step(s, seg()); }
void BM_meshcnn_cls_inference(benchmark::State& s) { inference(s, cls()); }
void BM_meshcnn_seg_inference(benchmark::State& s) { inference(s, seg()); }
void BM_meshcnn_prep_750(benchmark::State& s) { prep(s, cls()); }
void BM_meshcnn_prep_2250(benchmark::State& s) { prep(s, seg()); }

}  // namespace

BENCHMARK(BM_meshcnn_cls_train_step)->UseRealTime()->Unit(benchmark::kMillisecond)->MinTime(3.0);
BENCHMARK(BM_meshcnn_seg_train_step)->UseRealTime()->Unit(benchmark::kMillisecond)->MinTime(3.0);
BENCHMARK(BM_meshcnn_cls_inference)->UseRealTime()->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_meshcnn_seg_inference)->UseRealTime()->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_meshcnn_prep_750)->UseRealTime()->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_meshcnn_prep_2250)->UseRealTime()->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK_MAIN();
