#include "geograd/optim/sgd.h"

#include "geograd/autograd/grad_mode.h"
#include "geograd/core/parallel.h"

namespace geograd::optim {

SGD::SGD(std::vector<ParamGroup> groups, const SGDOptions& options)
    : Optimizer(std::move(groups), options.lr, options.weight_decay, "SGD"), opt_(options),
      momentum_(params_.size()) {
  GEOGRAD_CHECK(opt_.momentum >= 0, "SGD: invalid momentum ", opt_.momentum);
  GEOGRAD_CHECK(!opt_.nesterov || (opt_.momentum > 0 && opt_.dampening == 0),
                "SGD: nesterov momentum requires a momentum and zero dampening");
}

void SGD::step() {
  NoGradGuard no_grad;
  for (const Group& group : groups_)
    for (size_t i = group.begin; i < group.end; ++i) {
      const Tensor g = grad_of(i);
      if (!g.defined()) continue;
      const bool first = opt_.momentum != 0 && !momentum_[i].defined();
      if (first) momentum_[i] = Tensor::empty(params_[i].shape(), params_[i].dtype());
      dispatch_floating(params_[i].dtype(), "SGD", [&](auto zero) {
        using T = decltype(zero);
        T* p = params_[i].data<T>();
        const T* pg = g.data<T>();
        T* buf = opt_.momentum != 0 ? momentum_[i].data<T>() : nullptr;
        const T lr = T(group.lr), wd = T(group.weight_decay), mom = T(opt_.momentum), keep = T(1 - opt_.dampening);
        const bool nesterov = opt_.nesterov, decay = group.weight_decay != 0;
        parallel_for(params_[i].numel(), kOptimGrain, [&](int64_t b, int64_t e) {
          for (int64_t k = b; k < e; ++k) {
            T d = decay ? pg[k] + wd * p[k] : pg[k];
            if (buf) {
              buf[k] = first ? d : mom * buf[k] + keep * d;
              d = nesterov ? d + mom * buf[k] : buf[k];
            }
            p[k] -= lr * d;
          }
        });
      });
    }
}

std::map<std::string, Tensor> SGD::state() const {
  std::map<std::string, Tensor> out;
  for (size_t i = 0; i < momentum_.size(); ++i)
    if (momentum_[i].defined()) out[std::to_string(i) + ".momentum_buffer"] = momentum_[i];
  return out;
}

void SGD::load_state(const std::map<std::string, Tensor>& state) {
  std::vector<Tensor> loaded(params_.size());
  std::vector<std::string> known;
  for (size_t i = 0; i < params_.size(); ++i) {
    const std::string name = std::to_string(i) + ".momentum_buffer";
    if (!state.count(name)) continue;
    loaded[i] = state_entry(state, name, params_[i].shape(), params_[i].dtype());
    known.push_back(name);
  }
  check_state_names(state, known);
  momentum_ = std::move(loaded);
}

}  // namespace geograd::optim
