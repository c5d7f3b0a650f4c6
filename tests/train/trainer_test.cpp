// The shared training loop's bookkeeping: best and last checkpoints, the metrics
// file, and a run resumed with --stop-after / --resume continuing the record of
// the run it resumes (the best checkpoint is replaced only by a better epoch).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "geograd/core/error.h"
#include "geograd/optim/sgd.h"
#include "geograd/tensor/allocator.h"
#include "geograd/train/trainer.h"

using namespace geograd;

namespace {

// Test accuracy follows a script; save() writes the epoch it saves into the file.
class ScriptedTask : public train::Task {
 public:
  explicit ScriptedTask(std::vector<double> accuracy, int64_t n = 4) : accuracy_(std::move(accuracy)), n_(n) {}
  int64_t num_train() const override { return n_; }
  train::StepResult train_batch(const std::vector<int64_t>& idx, int epoch) override {
    epoch_ = epoch;
    batch_sizes.push_back(idx.size());
    Tensor::zeros({1 << 16});  // a training buffer, parked when freed
    return {1.0 * static_cast<double>(idx.size()), 0, static_cast<int64_t>(idx.size())};
  }
  std::map<std::string, double> evaluate() override {
    parked_at_evaluation = allocator_stats().cached_bytes;
    return {{"accuracy", accuracy_.at(epoch_ - 1)}};
  }
  int64_t parked_at_evaluation = -1;
  std::vector<size_t> batch_sizes;
  void save(const std::string& path, const std::map<std::string, std::string>& extra,
            const std::map<std::string, Tensor>&) override {
    std::ofstream(path) << extra.at("epoch");
  }

 private:
  std::vector<double> accuracy_;
  int64_t n_;
  int epoch_ = 0;
};

std::string read_all(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

int count_lines(const std::string& path) {
  std::ifstream in(path);
  int n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

struct TrainRun {
  explicit TrainRun(const std::string& out) {
    options.epochs = 5, options.batch_size = 2, options.out_path = out, options.quiet = true;
  }
  train::TrainSummary fit(ScriptedTask& task, int64_t resume_epoch, int stop_after) {
    Tensor w = Tensor::zeros({1}).set_requires_grad();
    optim::SGD sgd({w}, optim::SGDOptions{});
    optim::LrScheduler scheduler(sgd, optim::constant_lr());
    scheduler.set_epoch(resume_epoch);
    options.stop_after = stop_after;
    return train::fit(task, sgd, scheduler, options);
  }
  train::TrainerOptions options;
};

}  // namespace

TEST(Trainer, ResumedRunKeepsTheBestEpochAndTheWholeHistory) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "geograd_trainer_test";
  std::filesystem::create_directories(dir);
  const std::string out = (dir / "m.safetensors").string();
  ScriptedTask task({0.5, 0.9, 0.7, 0.8, 0.95});

  TrainRun first(out);
  const train::TrainSummary a = first.fit(task, 0, 3);
  EXPECT_EQ(a.best_epoch, 2);
  EXPECT_EQ(read_all(out), "2");
  EXPECT_EQ(read_all(train::last_checkpoint_path(out)), "3");
  EXPECT_EQ(task.parked_at_evaluation, 0) << "training buffers were still parked during evaluation";

  // Epoch 4 (0.8) is worse than epoch 2 (0.9): the best checkpoint must stay.
  TrainRun second(out);
  const train::TrainSummary b = second.fit(task, 3, 4);
  EXPECT_EQ(b.best_epoch, 2);
  EXPECT_DOUBLE_EQ(b.best_accuracy, 0.9);
  EXPECT_EQ(read_all(out), "2");
  ASSERT_EQ(b.epochs.size(), 4u);
  EXPECT_DOUBLE_EQ(b.epochs[1].test.at("accuracy"), 0.9);
  EXPECT_EQ(count_lines(train::metrics_path(out)), 4);

  TrainRun third(out);
  const train::TrainSummary c = third.fit(task, 4, 0);
  EXPECT_EQ(c.best_epoch, 5);
  EXPECT_EQ(read_all(out), "5");
  EXPECT_EQ(count_lines(train::metrics_path(out)), 5);
  std::filesystem::remove_all(dir);
}

TEST(Trainer, ResumeWithoutItsHistoryIsAClearError) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "geograd_trainer_test_missing";
  std::filesystem::create_directories(dir);
  const std::string out = (dir / "m.safetensors").string();
  ScriptedTask task({0.5, 0.9, 0.7, 0.8, 0.95});
  TrainRun run(out);
  try {
    run.fit(task, 2, 0);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("m.metrics.jsonl"), std::string::npos) << e.what();
  }
  std::ofstream(train::metrics_path(out)) << "{\"epoch\":1,\"lr\":0.1,\"loss\":1,\"train_accuracy\":0,\"seconds\":1}\n";
  EXPECT_THROW(run.fit(task, 2, 0), Error);  // one epoch recorded, two to resume from
  std::filesystem::remove_all(dir);
}

TEST(Trainer, DropLastSkipsThePartialBatchUnlessTheSplitIsSmallerThanABatch) {
  TrainRun run("");
  run.options.epochs = 2, run.options.batch_size = 4;
  ScriptedTask keep({0.5, 0.5}, 10);
  run.fit(keep, 0, 0);
  EXPECT_EQ(keep.batch_sizes, (std::vector<size_t>{4, 4, 2, 4, 4, 2}));
  run.options.drop_last = true;
  ScriptedTask drop({0.5, 0.5}, 10);
  run.fit(drop, 0, 0);
  EXPECT_EQ(drop.batch_sizes, (std::vector<size_t>{4, 4, 4, 4}));
  ScriptedTask small({0.5, 0.5}, 3);
  run.fit(small, 0, 0);
  EXPECT_EQ(small.batch_sizes, (std::vector<size_t>{3, 3}));
}
