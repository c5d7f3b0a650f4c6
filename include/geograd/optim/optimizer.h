#pragma once
// Optimiser base: parameters in torch-style groups, each with its own learning
// rate and weight decay (e.g. no decay for norms and biases); a plain list of
// parameters is one group. Schedulers set each group's learning rate between
// steps. step() updates parameters in place from their accumulated .grad()
// under NoGradGuard, element-parallel through parallel_for; parameters without a
// gradient are skipped. Every update is element-wise, so results do not depend
// on the thread count. Parameters are numbered across groups in order (group 0's
// first), as torch numbers them in its state_dict; state() uses those numbers.
//
// The optimisers live in geograd/optim/, beside nn/ rather than inside it: they
// act on any list of tensors (Module::parameters() or hand-made ones) and need
// nothing from nn.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "geograd/tensor/tensor.h"

namespace geograd::optim {

// One group as given to an optimiser: unset options take the optimiser's own.
struct ParamGroup {
  std::vector<Tensor> params;
  std::optional<double> lr;
  std::optional<double> weight_decay;
};

// All of `params` as one group with the optimiser's options.
inline std::vector<ParamGroup> one_group(std::vector<Tensor> params) { return {ParamGroup{std::move(params), {}, {}}}; }

// Two groups for `params`: tensors of rank >= 2 (weight matrices, kernels) with
// `weight_decay`, and rank 0/1 tensors (biases, norm scales and shifts) without.
std::vector<ParamGroup> decay_groups(const std::vector<Tensor>& params, double weight_decay);

class Optimizer {
 public:
  struct Group {
    size_t begin, end;  // its parameters are params()[begin, end)
    double lr;
    double weight_decay;
  };

  Optimizer(std::vector<ParamGroup> groups, double lr, double weight_decay, const char* who);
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
  // Group 0's learning rate (the only one without groups).
  double lr() const;
  // Sets every group's learning rate.
  void set_lr(double lr);
  size_t num_groups() const { return groups_.size(); }
  const Group& group(size_t g) const;
  void set_group_lr(size_t g, double lr);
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
  std::vector<Group> groups_;
  const char* who_;  // "SGD", "Adam", ... for error messages
};

// Grain of the element-parallel update loops.
constexpr int64_t kOptimGrain = 1 << 13;

}  // namespace geograd::optim
