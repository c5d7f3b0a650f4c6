#pragma once
// The training loop every model family shares: shuffled mini-batches from our own
// generator, optimiser and schedule steps, evaluation on the test split after each
// epoch, progress on stderr, and next to the checkpoint MODEL.safetensors:
//   MODEL.safetensors          best test accuracy so far
//   MODEL.last.safetensors     the latest epoch: the run's whole state (weights,
//                              optimiser, epoch, the history of every epoch);
//                              what --resume continues from
//   MODEL.metrics.jsonl        one JSON object per epoch (made from the history)
//   MODEL.curves.svg           loss and accuracy curves (likewise)
// Each epoch writes them in this order: best (if it is), last, then the two
// made from it, each file atomically (io/atomic_file.h). So a run killed at any
// point resumes from MODEL.last.safetensors into the same bits as a run never
// killed, and the side files are rewritten from its history.
// A task supplies the model-specific parts (batching, loss, metrics, checkpoint
// metadata) through the Task interface. A resumed run (the scheduler past epoch 0)
// first takes back the earlier epochs, so the best checkpoint, the metrics and
// the curves continue the run it resumes. The caching
// allocator's parked blocks are released around each evaluation (training and
// evaluation use different shapes; keeping both sets would add their peaks).
#include <algorithm>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "geograd/nn/module.h"
#include "geograd/optim/optimizer.h"
#include "geograd/optim/scheduler.h"

namespace geograd::train {

// Sums over one batch (the trainer divides).
struct StepResult {
  double loss_sum = 0;  // loss x number of examples (or of counted elements)
  int64_t correct = 0;  // for the running training accuracy
  int64_t count = 0;    // what loss_sum and correct are counted over
};

class Task {
 public:
  virtual ~Task() = default;
  virtual int64_t num_train() const = 0;
  // Forward and backward on these training examples (grads are zeroed before and
  // the optimiser steps after, by the trainer). `epoch` counts from 1.
  virtual StepResult train_batch(const std::vector<int64_t>& indices, int epoch) = 0;
  // Metrics on the test split; "accuracy" (a fraction) picks the best checkpoint.
  virtual std::map<std::string, double> evaluate() = 0;
  // Writes the model with its metadata (`extra` added) and, for the checkpoint a
  // run resumes from, the optimiser's state.
  virtual void save(const std::string& path, const std::map<std::string, std::string>& extra,
                    const std::map<std::string, Tensor>& optimizer_state) = 0;
};

struct TrainerOptions {
  int epochs = 1;          // length of the schedule
  int stop_after = 0;      // > 0: return after this epoch (the run can be resumed)
  int batch_size = 16;
  // Skip an epoch's last, partial batch (torch's DataLoader drop_last, which the
  // point models' references set); a split smaller than one batch still trains.
  bool drop_last = false;
  uint64_t seed = 0;
  std::string out_path;  // MODEL.safetensors; empty = write nothing
  bool quiet = false;
  // A resumed run: the history its checkpoint carries (JSON lines, one epoch
  // each); empty: read from MODEL.metrics.jsonl (checkpoints of older versions).
  std::string history;
  // The last epoch this run trains.
  int last_epoch() const { return stop_after > 0 ? std::min(stop_after, epochs) : epochs; }
};

struct EpochRecord {
  int epoch = 0;
  double lr = 0, loss = 0, train_accuracy = 0, seconds = 0;
  std::map<std::string, double> test;  // from Task::evaluate
};

struct TrainSummary {
  std::vector<EpochRecord> epochs;
  int best_epoch = 0;
  double best_accuracy = 0;
  double total_seconds = 0;
  const EpochRecord& last() const { return epochs.back(); }
};

// Paths of the files written beside `out_path`.
std::string last_checkpoint_path(const std::string& out_path);
std::string metrics_path(const std::string& out_path);
std::string curves_path(const std::string& out_path);

// A training checkpoint's metadata (`extra`, read from `path`) as a resumed
// run needs it: the epoch it ends (returned) and its history (into options).
int64_t resume_epoch(const std::map<std::string, std::string>& extra, const std::string& path,
                     TrainerOptions& options);

// Continues the run saved in the training checkpoint `path` (MODEL.last.safetensors),
// which the family has read and checked against this run's configuration: its
// `weights` go into `net`, its `optimizer_state` (which must be there: a best
// checkpoint has none) into `optimizer`, the epoch it ends into `scheduler` and its
// history (both from `extra`, its metadata) into `options`.
void resume(const std::string& path, const std::map<std::string, std::string>& extra,
            const std::map<std::string, Tensor>& weights, const std::map<std::string, Tensor>& optimizer_state,
            nn::Module& net, optim::Optimizer& optimizer, optim::LrScheduler& scheduler, TrainerOptions& options);

TrainSummary fit(Task& task, optim::Optimizer& optimizer, optim::LrScheduler& scheduler, const TrainerOptions& options);

}  // namespace geograd::train
