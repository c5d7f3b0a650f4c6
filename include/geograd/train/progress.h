#pragma once
// Progress of a long run on stderr: one line per epoch (epoch, loss, accuracies,
// time per epoch, ETA), and within an epoch a live "batch i/n" line when stderr is
// a terminal. Quiet mode prints nothing.
#include <chrono>
#include <map>
#include <string>

namespace geograd::train {

class Progress {
 public:
  Progress(int total_epochs, bool quiet);
  void start_epoch(int epoch, int num_batches);
  void batch_done(int batch, double running_loss);
  // values: e.g. {"loss", 0.31}, {"train_acc", 0.9}, {"test_acc", 0.88}
  void end_epoch(const std::map<std::string, double>& values);
  void message(const std::string& line);  // a log line (also silenced by quiet)
  double epoch_seconds() const { return last_epoch_seconds_; }

 private:
  using Clock = std::chrono::steady_clock;
  int total_, epoch_ = 0, batches_ = 0;
  bool quiet_, tty_;
  Clock::time_point run_start_, epoch_start_;
  double last_epoch_seconds_ = 0;
  int epochs_done_ = 0;
};

// "1h02m", "3m05s", "12s"
std::string format_duration(double seconds);

}  // namespace geograd::train
