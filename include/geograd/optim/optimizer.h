#pragma once
// Optimiser base: a flat list of parameters (no param groups) and one learning
// rate that schedulers set between steps. step() updates parameters in place
// from their accumulated .grad() under NoGradGuard, element-parallel through
// parallel_for; parameters without a gradient are skipped. Every update is
// element-wise, so results do not depend on the thread count.
//
// The optimisers live in geograd/optim/, beside nn/ rather than inside it: they
// act on any list of tensors (Module::parameters() or hand-made ones) and need
// nothing from nn.
#include <map>
#include <string>
#include <vector>

#include "geograd/tensor/tensor.h"

namespace geograd::optim {

class Optimizer {
 public:
  Optimizer(std::vector<Tensor> params, double lr, const char* who);
  virtual ~Optimizer() = default;
  Optimizer(const Optimizer&) = delete;
  Optimizer& operator=(const Optimizer&) = delete;

  virtual void step() = 0;
  // The running state (moments, momentum buffers, step counts) by name, "<i>.<what>"
  // for parameter i with torch's names (exp_avg, exp_avg_sq, momentum_buffer, ...),
  // so a checkpoint can carry it and a resumed run continue exactly.
  virtual std::map<std::string, Tensor> state() const = 0;
  // Restores state(); names, shapes and dtypes must match this optimiser's parameters.
  virtual void load_state(const std::map<std::string, Tensor>& state) = 0;
  void zero_grad();
  double lr() const { return lr_; }
  void set_lr(double lr);
  const std::vector<Tensor>& params() const { return params_; }

 protected:
  // A copy of state[name], checked to have `shape` and `dtype`.
  Tensor state_entry(const std::map<std::string, Tensor>& state, const std::string& name, const Shape& shape,
                     DType dtype) const;
  // Throws naming the first entry of `state` that is not in `known`.
  void check_state_names(const std::map<std::string, Tensor>& state, const std::vector<std::string>& known) const;
  // Parameter i's gradient, checked against the parameter; undefined if it has none.
  Tensor grad_of(size_t i) const;

  std::vector<Tensor> params_;
  double lr_;
  const char* who_;  // "SGD", "Adam", ... for error messages
};

// Grain of the element-parallel update loops.
constexpr int64_t kOptimGrain = 1 << 13;

}  // namespace geograd::optim
