#include "geograd/train/progress.h"

#include <unistd.h>

#include <cstdio>
#include <sstream>

namespace geograd::train {

std::string format_duration(double seconds) {
  const long s = static_cast<long>(seconds + 0.5);
  char buf[32];
  if (s >= 3600)
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", s / 3600, (s % 3600) / 60);
  else if (s >= 60)
    std::snprintf(buf, sizeof buf, "%ldm%02lds", s / 60, s % 60);
  else
    std::snprintf(buf, sizeof buf, "%lds", s);
  return buf;
}

Progress::Progress(int total_epochs, bool quiet)
    : total_(total_epochs), quiet_(quiet), tty_(isatty(STDERR_FILENO)), run_start_(Clock::now()) {}

void Progress::start_epoch(int epoch, int num_batches) {
  epoch_ = epoch;
  batches_ = num_batches;
  epoch_start_ = Clock::now();
}

void Progress::batch_done(int batch, double running_loss) {
  if (quiet_ || !tty_) return;
  std::fprintf(stderr, "\repoch %d/%d  batch %d/%d  loss %.4f   ", epoch_, total_, batch, batches_, running_loss);
  std::fflush(stderr);
}

void Progress::end_epoch(const std::map<std::string, double>& values) {
  const auto now = Clock::now();
  last_epoch_seconds_ = std::chrono::duration<double>(now - epoch_start_).count();
  ++epochs_done_;
  if (quiet_) return;
  const double elapsed = std::chrono::duration<double>(now - run_start_).count();
  const double eta = elapsed / epochs_done_ * (total_ - epoch_);
  std::ostringstream line;
  line << "epoch " << epoch_ << "/" << total_;
  for (const auto& [k, v] : values) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "  %s %.4f", k.c_str(), v);
    line << buf;
  }
  line << "  " << format_duration(last_epoch_seconds_) << "/epoch  ETA " << format_duration(eta);
  std::fprintf(stderr, "%s%s\n", tty_ ? "\r\033[K" : "", line.str().c_str());
}

void Progress::message(const std::string& line) {
  if (!quiet_) std::fprintf(stderr, "%s\n", line.c_str());
}

}  // namespace geograd::train
