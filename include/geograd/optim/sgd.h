#pragma once
// Stochastic gradient descent with torch.optim.SGD's semantics, per element:
//   d = g + weight_decay * p
//   momentum != 0:  b = d on the first step, else b = momentum * b + (1 - dampening) * d
//                   d = nesterov ? d + momentum * b : b
//   p -= lr * d
// lr and weight_decay are per parameter group (the options give the defaults).
#include "geograd/optim/optimizer.h"

namespace geograd::optim {

struct SGDOptions {
  double lr = 1e-3;
  double momentum = 0;
  double dampening = 0;
  double weight_decay = 0;
  bool nesterov = false;  // needs momentum > 0 and dampening == 0, as in torch
};

class SGD : public Optimizer {
 public:
  SGD(std::vector<Tensor> params, const SGDOptions& options) : SGD(one_group(std::move(params)), options) {}
  SGD(std::vector<ParamGroup> groups, const SGDOptions& options);
  void step() override;
  std::map<std::string, Tensor> state() const override;
  void load_state(const std::map<std::string, Tensor>& state) override;
  const SGDOptions& options() const { return opt_; }

 private:
  SGDOptions opt_;
  std::vector<Tensor> momentum_;  // one buffer per parameter, created at its first step
};

}  // namespace geograd::optim
