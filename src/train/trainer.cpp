#include "geograd/train/trainer.h"

#include <chrono>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "geograd/core/error.h"
#include "geograd/core/random.h"
#include "geograd/io/atomic_file.h"
#include "geograd/tensor/allocator.h"
#include "geograd/train/progress.h"
#include "geograd/train/svg_plot.h"

namespace geograd::train {

namespace {
std::string stem_of(const std::string& out_path) {
  const std::string ext = ".safetensors";
  if (out_path.size() > ext.size() && out_path.compare(out_path.size() - ext.size(), ext.size(), ext) == 0)
    return out_path.substr(0, out_path.size() - ext.size());
  return out_path;
}

nlohmann::json to_json(const EpochRecord& r) {
  nlohmann::json j = {{"epoch", r.epoch}, {"lr", r.lr}, {"loss", r.loss}, {"train_accuracy", r.train_accuracy},
                      {"seconds", r.seconds}};
  for (const auto& [k, v] : r.test) j["test_" + k] = v;
  return j;
}

EpochRecord from_json(const nlohmann::json& j) {
  EpochRecord r;
  r.epoch = j.at("epoch"), r.lr = j.at("lr"), r.loss = j.at("loss");
  r.train_accuracy = j.at("train_accuracy"), r.seconds = j.at("seconds");
  for (const auto& [k, v] : j.items())
    if (k.rfind("test_", 0) == 0 && v.is_number()) r.test[k.substr(5)] = v;
  return r;
}

double accuracy_of(const EpochRecord& r) { return r.test.count("accuracy") ? r.test.at("accuracy") : r.train_accuracy; }

void record_epoch(TrainSummary& s, const EpochRecord& r) {
  s.epochs.push_back(r);
  if (s.best_epoch == 0 || accuracy_of(r) > s.best_accuracy) s.best_epoch = r.epoch, s.best_accuracy = accuracy_of(r);
}

// A resumed run continues the record of the run it resumes: epochs 1..`epoch` from
// MODEL.metrics.jsonl, so the best checkpoint is replaced only by a better epoch and
// the metrics and curves keep the whole history.
void restore_history(const std::string& out_path, int64_t epoch, TrainSummary& s) {
  std::ifstream in(metrics_path(out_path));
  GEOGRAD_CHECK(in, "resuming at epoch ", epoch, " needs the run's history, ", metrics_path(out_path),
                ", which cannot be read");
  std::string line;
  int line_no = 0;
  while (std::getline(in, line) && static_cast<int64_t>(s.epochs.size()) < epoch) {
    ++line_no;
    EpochRecord r;
    try {
      r = from_json(nlohmann::json::parse(line));
    } catch (const nlohmann::json::exception& e) {
      throw IoError(metrics_path(out_path) + ":" + std::to_string(line_no) + ": not an epoch record (" + e.what() +
                    ")");
    }
    GEOGRAD_CHECK(r.epoch == line_no, metrics_path(out_path), ":", line_no, ": expected epoch ", line_no, ", found ",
                  r.epoch);
    record_epoch(s, r);
  }
  GEOGRAD_CHECK(static_cast<int64_t>(s.epochs.size()) == epoch, metrics_path(out_path), " records ", s.epochs.size(),
                " epochs, but the checkpoint resumes after epoch ", epoch);
}

void write_outputs(const std::string& out_path, const TrainSummary& s) {
  std::string lines;
  for (const EpochRecord& r : s.epochs) lines += to_json(r).dump() + "\n";
  io::write_file_atomically(metrics_path(out_path), lines);
  std::vector<Curve> curves{{"loss", {}, false}, {"train accuracy", {}, true}, {"test accuracy", {}, true}};
  for (const EpochRecord& r : s.epochs) {
    curves[0].values.push_back(r.loss);
    curves[1].values.push_back(r.train_accuracy);
    auto it = r.test.find("accuracy");
    curves[2].values.push_back(it == r.test.end() ? NAN : it->second);
  }
  write_svg(curves_path(out_path), curves, "training curves: " + stem_of(out_path));
}
}  // namespace

std::string last_checkpoint_path(const std::string& out_path) { return stem_of(out_path) + ".last.safetensors"; }
std::string metrics_path(const std::string& out_path) { return stem_of(out_path) + ".metrics.jsonl"; }
std::string curves_path(const std::string& out_path) { return stem_of(out_path) + ".curves.svg"; }

TrainSummary fit(Task& task, optim::Optimizer& optimizer, optim::LrScheduler& scheduler, const TrainerOptions& opt) {
  GEOGRAD_CHECK(opt.epochs >= 1 && opt.batch_size >= 1, "training needs epochs >= 1 and batch size >= 1 (got ",
                opt.epochs, " and ", opt.batch_size, ")");
  const int64_t n = task.num_train();
  GEOGRAD_CHECK(n > 0, "the training split is empty");
  Progress progress(opt.epochs, opt.quiet);
  TrainSummary summary;
  const auto start = std::chrono::steady_clock::now();
  const int last_epoch = opt.last_epoch();
  GEOGRAD_CHECK(scheduler.epoch() < last_epoch, "nothing to train: the run is at epoch ", scheduler.epoch(),
                " and stops after epoch ", last_epoch);
  if (scheduler.epoch() > 0 && !opt.out_path.empty()) restore_history(opt.out_path, scheduler.epoch(), summary);
  for (int epoch = static_cast<int>(scheduler.epoch()) + 1; epoch <= last_epoch; ++epoch) {
    // One generator per epoch, so a resumed run shuffles as an uninterrupted one.
    const std::vector<int> order = Rng(hash_draw(opt.seed ^ 0x5eedull, epoch)).permutation(static_cast<int>(n));
    const int num_batches = static_cast<int>(opt.drop_last && n >= opt.batch_size ? n / opt.batch_size
                                                                                 : (n + opt.batch_size - 1) / opt.batch_size);
    progress.start_epoch(epoch, num_batches);
    EpochRecord rec;
    rec.epoch = epoch;
    rec.lr = optimizer.lr();
    StepResult total;
    for (int b = 0; b < num_batches; ++b) {
      std::vector<int64_t> idx(order.begin() + b * opt.batch_size,
                               order.begin() + std::min<int64_t>(n, (b + 1) * int64_t{opt.batch_size}));
      optimizer.zero_grad();
      const StepResult r = task.train_batch(idx, epoch);
      GEOGRAD_CHECK(std::isfinite(r.loss_sum), "training diverged: the loss is ", r.loss_sum, " at epoch ", epoch,
                    " batch ", b + 1, " (try a lower --lr)");
      optimizer.step();
      total.loss_sum += r.loss_sum, total.correct += r.correct, total.count += r.count;
      progress.batch_done(b + 1, total.loss_sum / std::max<int64_t>(total.count, 1));
    }
    scheduler.step();
    rec.loss = total.loss_sum / std::max<int64_t>(total.count, 1);
    rec.train_accuracy = static_cast<double>(total.correct) / std::max<int64_t>(total.count, 1);
    // Evaluation allocates other shapes than training: hand the parked training
    // buffers back before it and its own after it, so the two sets never add up.
    release_cached();
    rec.test = task.evaluate();
    release_cached();
    std::map<std::string, double> shown{{"loss", rec.loss}, {"train_acc", rec.train_accuracy}};
    for (const auto& [k, v] : rec.test) shown["test_" + k] = v;
    progress.end_epoch(shown);
    rec.seconds = progress.epoch_seconds();
    record_epoch(summary, rec);
    const double acc = accuracy_of(rec);
    const bool best = summary.best_epoch == epoch;
    if (!opt.out_path.empty()) {
      const std::map<std::string, std::string> meta{{"epoch", std::to_string(epoch)},
                                                    {"test_accuracy", std::to_string(acc)}};
      task.save(last_checkpoint_path(opt.out_path), meta, optimizer.state());
      if (best) task.save(opt.out_path, meta, {});
      write_outputs(opt.out_path, summary);
    }
  }
  summary.total_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace geograd::train
