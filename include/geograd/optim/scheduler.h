#pragma once
// Learning-rate schedules as closed forms lr(base_lr, epoch), and LrScheduler,
// which applies one to an optimiser: like torch's schedulers it sets lr(base, 0)
// when built and lr(base, epoch + 1) at each step() (call it once per epoch),
// for every parameter group from that group's own base learning rate.
// Schedules compose (linear_warmup wraps another), and a resumed run restores its
// position with set_epoch().
#include <functional>
#include <vector>

#include "geograd/optim/optimizer.h"

namespace geograd::optim {

using Schedule = std::function<double(double base_lr, int64_t epoch)>;

// base_lr at every epoch.
Schedule constant_lr();
// StepLR: base_lr * gamma^floor(epoch / step_size).
Schedule step_lr(int64_t step_size, double gamma = 0.1);
// CosineAnnealingLR (torch's closed form):
//   eta_min + (base_lr - eta_min) * (1 + cos(pi * epoch / t_max)) / 2.
Schedule cosine_annealing(int64_t t_max, double eta_min = 0.0);
// MeshCNN's lr_policy 'lambda': constant for niter epochs, then linear decay to 0
// over niter_decay epochs:
//   base_lr * (1 - max(0, epoch + 1 + epoch_count - niter) / (niter_decay + 1)).
Schedule meshcnn_linear_decay(int64_t niter, int64_t niter_decay, int64_t epoch_count = 1);
// Multiplies `inner` by a factor rising linearly from start_factor at epoch 0 to 1
// at warmup_epochs (torch's LinearLR), then leaves it alone.
Schedule linear_warmup(Schedule inner, int64_t warmup_epochs, double start_factor = 0.0);

class LrScheduler {
 public:
  // Each group's base learning rate is its learning rate at construction.
  LrScheduler(Optimizer& optimizer, Schedule schedule);
  void step();  // next epoch
  void set_epoch(int64_t epoch);
  int64_t epoch() const { return epoch_; }
  double lr() const { return optimizer_.lr(); }
  double base_lr() const { return base_lrs_.empty() ? 0.0 : base_lrs_[0]; }  // group 0's
  const std::vector<double>& base_lrs() const { return base_lrs_; }

 private:
  Optimizer& optimizer_;
  Schedule schedule_;
  std::vector<double> base_lrs_;
  int64_t epoch_ = 0;
};

}  // namespace geograd::optim
