#include "geograd/train/trainer.h"

#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>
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

std::string history_lines(const TrainSummary& s) {
  std::string lines;
  for (const EpochRecord& r : s.epochs) lines += to_json(r).dump() + "\n";
  return lines;
}

// A resumed run continues the record of the run it resumes: epochs 1..`epoch`,
// so the best checkpoint is replaced only by a better epoch and the metrics and
// curves keep the whole history. `source` names where the lines came from.
void restore_history(std::istream& in, const std::string& source, int64_t epoch, TrainSummary& s) {
  std::string line;
  int line_no = 0;
  while (static_cast<int64_t>(s.epochs.size()) < epoch && std::getline(in, line)) {
    ++line_no;
    EpochRecord r;
    try {
      r = from_json(nlohmann::json::parse(line));
    } catch (const nlohmann::json::exception& e) {
      throw IoError(source + ":" + std::to_string(line_no) + ": not an epoch record (" + e.what() + ")");
    }
    GEOGRAD_CHECK(r.epoch == line_no, source, ":", line_no, ": expected epoch ", line_no, ", found ", r.epoch);
    record_epoch(s, r);
  }
  GEOGRAD_CHECK(static_cast<int64_t>(s.epochs.size()) == epoch, source, " records ", s.epochs.size(),
                " epochs, but the checkpoint resumes after epoch ", epoch);
}

void restore_history(const TrainerOptions& opt, int64_t epoch, TrainSummary& s) {
  if (!opt.history.empty()) {
    std::istringstream in(opt.history);
    return restore_history(in, "the resumed checkpoint's history", epoch, s);
  }
  // A checkpoint written before the history moved into it.
  std::ifstream in(metrics_path(opt.out_path));
  GEOGRAD_CHECK(in, "resuming at epoch ", epoch, " needs the run's history, ", metrics_path(opt.out_path),
                ", which cannot be read");
  restore_history(in, metrics_path(opt.out_path), epoch, s);
}

void write_outputs(const std::string& out_path, const TrainSummary& s) {
  io::write_file_atomically(metrics_path(out_path), history_lines(s));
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

int64_t resume_epoch(const std::map<std::string, std::string>& extra, const std::string& path,
                     TrainerOptions& options) {
  const auto epoch = extra.find("epoch");
  GEOGRAD_CHECK(epoch != extra.end(), path, " does not record its epoch");
  int64_t e = 0;
  try {
    e = std::stoll(epoch->second);
  } catch (const std::exception&) {
    throw IoError(path + ": the epoch '" + epoch->second + "' is not a number");
  }
  GEOGRAD_CHECK_AS(IoError, e >= 1, path, ": the epoch ", e, " is not a finished epoch");
  const auto history = extra.find("history");
  if (history != extra.end()) options.history = history->second;
  return e;
}

void resume(const std::string& path, const std::map<std::string, std::string>& extra,
            const std::map<std::string, Tensor>& weights, const std::map<std::string, Tensor>& optimizer_state,
            nn::Module& net, optim::Optimizer& optimizer, optim::LrScheduler& scheduler, TrainerOptions& options) {
  GEOGRAD_CHECK(!optimizer_state.empty(), path,
                " holds no optimiser state: resume from the MODEL.last.safetensors a run writes");
  net.load_state(weights);
  optimizer.load_state(optimizer_state);
  scheduler.set_epoch(resume_epoch(extra, path, options));
}

TrainSummary fit(Task& task, optim::Optimizer& optimizer, optim::LrScheduler& scheduler, const TrainerOptions& opt) {
  GEOGRAD_CHECK(opt.epochs >= 1 && opt.batch_size >= 1, "training needs epochs >= 1 and batch size >= 1 (got ",
                opt.epochs, " and ", opt.batch_size, ")");
  const int64_t n = task.num_train();
  GEOGRAD_CHECK(n > 0, "the training split is empty");
  Progress progress(opt.epochs, opt.quiet);
  TrainSummary summary;
  const auto start = std::chrono::steady_clock::now();
  const int last_epoch = opt.last_epoch();
  if (scheduler.epoch() > 0 && (!opt.history.empty() || !opt.out_path.empty()))
    restore_history(opt, scheduler.epoch(), summary);
  if (scheduler.epoch() >= last_epoch) {
    // Still remake the side files: the run may have been killed after its last checkpoint.
    if (!opt.out_path.empty()) write_outputs(opt.out_path, summary);
    throw Error("nothing to train: the run is at epoch " + std::to_string(scheduler.epoch()) +
                " and stops after epoch " + std::to_string(last_epoch));
  }
  for (int epoch = static_cast<int>(scheduler.epoch()) + 1; epoch <= last_epoch; ++epoch) {
    // One generator per epoch, so a resumed run shuffles as an uninterrupted one;
    // likewise the global one that dropout draws from.
    const std::vector<int> order = Rng(hash_draw(opt.seed ^ 0x5eedull, epoch)).permutation(static_cast<int>(n));
    manual_seed(hash_draw(opt.seed ^ 0xd209u, epoch));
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
      // The last checkpoint is the run's state; it is written after the best
      // one, so a run killed between the two resumes into the same bits, and
      // it carries the history the side files are made from.
      std::map<std::string, std::string> meta{{"epoch", std::to_string(epoch)},
                                              {"test_accuracy", std::to_string(acc)}};
      if (best) task.save(opt.out_path, meta, {});
      meta["history"] = history_lines(summary);
      task.save(last_checkpoint_path(opt.out_path), meta, optimizer.state());
      write_outputs(opt.out_path, summary);
    }
  }
  summary.total_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace geograd::train
