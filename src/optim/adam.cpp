#include "geograd/optim/adam.h"

#include <algorithm>
#include <cmath>

#include "geograd/autograd/grad_mode.h"
#include "geograd/core/parallel.h"

namespace geograd::optim {

Adam::Adam(std::vector<Tensor> params, const AdamOptions& options, bool decoupled, const char* who)
    : Optimizer(std::move(params), options.lr, who), opt_(options), decoupled_(decoupled), state_(params_.size()) {
  GEOGRAD_CHECK(opt_.beta1 >= 0 && opt_.beta1 < 1, who_, ": invalid beta1 ", opt_.beta1, " (need 0 <= beta1 < 1)");
  GEOGRAD_CHECK(opt_.beta2 >= 0 && opt_.beta2 < 1, who_, ": invalid beta2 ", opt_.beta2, " (need 0 <= beta2 < 1)");
  GEOGRAD_CHECK(opt_.eps >= 0, who_, ": invalid eps ", opt_.eps);
  GEOGRAD_CHECK(opt_.weight_decay >= 0, who_, ": invalid weight_decay ", opt_.weight_decay);
}

void Adam::step() {
  NoGradGuard no_grad;
  for (size_t i = 0; i < params_.size(); ++i) {
    const Tensor g = grad_of(i);
    if (!g.defined()) continue;
    State& s = state_[i];
    const Tensor& param = params_[i];
    if (s.step == 0) {
      s.m = Tensor::zeros(param.shape(), param.dtype());
      s.v = Tensor::zeros(param.shape(), param.dtype());
      if (opt_.amsgrad) s.vmax = Tensor::zeros(param.shape(), param.dtype());
    }
    ++s.step;
    const double t = static_cast<double>(s.step);
    const double step_size = lr_ / (1 - std::pow(opt_.beta1, t));
    const double bc2_sqrt = std::sqrt(1 - std::pow(opt_.beta2, t));
    dispatch_floating(param.dtype(), who_, [&](auto zero) {
      using T = decltype(zero);
      T* p = param.data<T>();
      const T* pg = g.data<T>();
      T *m = s.m.data<T>(), *v = s.v.data<T>(), *vmax = opt_.amsgrad ? s.vmax.data<T>() : nullptr;
      // 1 - beta in double, then rounded once (float(1) - float(0.999) is off by 1e-5 relative).
      const T b1 = T(opt_.beta1), b2 = T(opt_.beta2), c1 = T(1 - opt_.beta1), c2 = T(1 - opt_.beta2);
      const T eps = T(opt_.eps), wd = T(opt_.weight_decay);
      const T lr_step = T(step_size), bc2s = T(bc2_sqrt), decay = T(1 - lr_ * opt_.weight_decay);
      const bool l2 = !decoupled_ && opt_.weight_decay != 0, decoupled = decoupled_ && opt_.weight_decay != 0;
      parallel_for(param.numel(), kOptimGrain, [&](int64_t b, int64_t e) {
        for (int64_t k = b; k < e; ++k) {
          const T gk = l2 ? pg[k] + wd * p[k] : pg[k];
          if (decoupled) p[k] *= decay;
          m[k] = b1 * m[k] + c1 * gk;
          v[k] = b2 * v[k] + c2 * gk * gk;
          T vk = v[k];
          if (vmax) vk = vmax[k] = std::max(vmax[k], vk);
          p[k] -= lr_step * (m[k] / (std::sqrt(vk) / bc2s + eps));
        }
      });
    });
  }
}

std::map<std::string, Tensor> Adam::state() const {
  std::map<std::string, Tensor> out;
  for (size_t i = 0; i < state_.size(); ++i) {
    const State& s = state_[i];
    if (s.step == 0) continue;
    const std::string k = std::to_string(i) + ".";
    out[k + "step"] = Tensor::full(Shape{}, static_cast<double>(s.step), DType::I64);
    out[k + "exp_avg"] = s.m;
    out[k + "exp_avg_sq"] = s.v;
    if (opt_.amsgrad) out[k + "max_exp_avg_sq"] = s.vmax;
  }
  return out;
}

void Adam::load_state(const std::map<std::string, Tensor>& state) {
  std::vector<State> loaded(params_.size());
  std::vector<std::string> known;
  for (size_t i = 0; i < params_.size(); ++i) {
    const std::string k = std::to_string(i) + ".";
    if (!state.count(k + "step")) continue;
    const Tensor& p = params_[i];
    State& s = loaded[i];
    s.step = static_cast<int64_t>(state_entry(state, k + "step", Shape{}, DType::I64).item());
    GEOGRAD_CHECK(s.step >= 1, who_, " state: '", k, "step' is ", s.step);
    s.m = state_entry(state, k + "exp_avg", p.shape(), p.dtype());
    s.v = state_entry(state, k + "exp_avg_sq", p.shape(), p.dtype());
    known.insert(known.end(), {k + "step", k + "exp_avg", k + "exp_avg_sq"});
    if (opt_.amsgrad) {
      s.vmax = state_entry(state, k + "max_exp_avg_sq", p.shape(), p.dtype());
      known.push_back(k + "max_exp_avg_sq");
    }
  }
  check_state_names(state, known);
  state_ = std::move(loaded);
}

}  // namespace geograd::optim
