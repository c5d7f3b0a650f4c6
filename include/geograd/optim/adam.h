#pragma once
// Adam and AdamW with torch.optim's formulas, per element at step t (from 1):
//   Adam:   g = g + weight_decay * p            (L2 penalty folded into the gradient)
//   AdamW:  p = p * (1 - lr * weight_decay)     (decoupled decay, before the update)
//   m = beta1 * m + (1 - beta1) * g
//   v = beta2 * v + (1 - beta2) * g^2           (amsgrad: vmax = max(vmax, v), used below)
//   p -= (lr / (1 - beta1^t)) * m / (sqrt(v) / sqrt(1 - beta2^t) + eps)
// eps sits outside the square root, as in torch. lr and weight_decay are per
// parameter group (the options give the defaults); one fused pass per parameter.
#include "geograd/optim/optimizer.h"

namespace geograd::optim {

struct AdamOptions {
  double lr = 1e-3;
  double beta1 = 0.9, beta2 = 0.999;
  double eps = 1e-8;
  double weight_decay = 0;
  bool amsgrad = false;
};

// torch.optim.AdamW's defaults: as Adam but weight_decay = 0.01.
struct AdamWOptions : AdamOptions {
  AdamWOptions() { weight_decay = 1e-2; }
};

class Adam : public Optimizer {
 public:
  Adam(std::vector<Tensor> params, const AdamOptions& options) : Adam(one_group(std::move(params)), options) {}
  Adam(std::vector<ParamGroup> groups, const AdamOptions& options) : Adam(std::move(groups), options, false, "Adam") {}
  void step() override;
  std::map<std::string, Tensor> state() const override;
  void load_state(const std::map<std::string, Tensor>& state) override;
  const AdamOptions& options() const { return opt_; }

 protected:
  Adam(std::vector<ParamGroup> groups, const AdamOptions& options, bool decoupled, const char* who);

 private:
  struct State {
    int64_t step = 0;
    Tensor m, v, vmax;  // vmax only with amsgrad
  };
  AdamOptions opt_;
  bool decoupled_;
  std::vector<State> state_;
};

class AdamW : public Adam {
 public:
  AdamW(std::vector<Tensor> params, const AdamWOptions& options = {})
      : AdamW(one_group(std::move(params)), options) {}
  AdamW(std::vector<ParamGroup> groups, const AdamWOptions& options = {})
      : Adam(std::move(groups), options, true, "AdamW") {}
};

}  // namespace geograd::optim
