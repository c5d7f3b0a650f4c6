#include "geograd/optim/scheduler.h"

#include <algorithm>
#include <cmath>

namespace geograd::optim {

Schedule constant_lr() {
  return [](double base, int64_t) { return base; };
}

Schedule step_lr(int64_t step_size, double gamma) {
  GEOGRAD_CHECK(step_size > 0, "step_lr: step_size must be positive, got ", step_size);
  GEOGRAD_CHECK(gamma > 0, "step_lr: gamma must be positive, got ", gamma);
  return [=](double base, int64_t epoch) {
    return base * std::pow(gamma, static_cast<double>(epoch / step_size));
  };
}

Schedule cosine_annealing(int64_t t_max, double eta_min) {
  GEOGRAD_CHECK(t_max > 0, "cosine_annealing: t_max must be positive, got ", t_max);
  return [=](double base, int64_t epoch) {
    const double phase = M_PI * static_cast<double>(epoch) / static_cast<double>(t_max);
    return eta_min + (base - eta_min) * (1 + std::cos(phase)) / 2;
  };
}

Schedule meshcnn_linear_decay(int64_t niter, int64_t niter_decay, int64_t epoch_count) {
  GEOGRAD_CHECK(niter >= 0 && niter_decay >= 0, "meshcnn_linear_decay: niter (", niter, ") and niter_decay (",
                niter_decay, ") must be non-negative");
  return [=](double base, int64_t epoch) {
    const int64_t into_decay = std::max<int64_t>(0, epoch + 1 + epoch_count - niter);
    return base * (1.0 - static_cast<double>(into_decay) / static_cast<double>(niter_decay + 1));
  };
}

Schedule linear_warmup(Schedule inner, int64_t warmup_epochs, double start_factor) {
  GEOGRAD_CHECK(inner != nullptr, "linear_warmup: no inner schedule");
  GEOGRAD_CHECK(warmup_epochs > 0, "linear_warmup: warmup_epochs must be positive, got ", warmup_epochs);
  GEOGRAD_CHECK(start_factor >= 0 && start_factor <= 1, "linear_warmup: start_factor must be in [0, 1], got ",
                start_factor);
  return [=](double base, int64_t epoch) {
    const double done = static_cast<double>(std::min(epoch, warmup_epochs)) / static_cast<double>(warmup_epochs);
    return inner(base, epoch) * (start_factor + (1 - start_factor) * done);
  };
}

LrScheduler::LrScheduler(Optimizer& optimizer, Schedule schedule)
    : optimizer_(optimizer), schedule_(std::move(schedule)) {
  GEOGRAD_CHECK(schedule_ != nullptr, "LrScheduler: no schedule");
  for (size_t g = 0; g < optimizer_.num_groups(); ++g) base_lrs_.push_back(optimizer_.group(g).lr);
  set_epoch(0);
}

void LrScheduler::step() { set_epoch(epoch_ + 1); }

void LrScheduler::set_epoch(int64_t epoch) {
  GEOGRAD_CHECK(epoch >= 0, "LrScheduler: negative epoch ", epoch);
  epoch_ = epoch;
  // Schedules may dip a hair below zero through rounding (cosine at t_max).
  for (size_t g = 0; g < base_lrs_.size(); ++g)
    optimizer_.set_group_lr(g, std::max(0.0, schedule_(base_lrs_[g], epoch_)));
}

}  // namespace geograd::optim
