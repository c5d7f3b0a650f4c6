#include "geograd/optim/adam.h"

#include <algorithm>
#include <cmath>
#include <type_traits>

#include <Eigen/Core>

#include "geograd/autograd/grad_mode.h"
#include "geograd/core/parallel.h"

namespace geograd::optim {

namespace {
// Per-step constants of one parameter's update, rounded once to T.
template <class T>
struct AdamCoeffs {
  T b1, b2, c1, c2, eps, wd, lr_step, bc2s, decay;
};

// Elements per block of the update: the block's five arrays (20 KiB in float)
// stay in L1 between the statements below, so memory is read and written once.
// Blocks start at fixed multiples of kBlock, so which elements take Eigen's
// vector path does not depend on the thread count.
constexpr int64_t kBlock = 1024;

// The fused update of elements [0, n), n <= kBlock, through Eigen arrays (its
// vector sqrt and division; std::sqrt does not vectorise under -fmath-errno).
// With EIGEN_FAST_MATH (Eigen's default) its AVX-512 sqrt is rsqrt + Newton steps
// (one for float, two for double): within an ulp or two of the exact root, and 0
// for v below the smallest normal number, where eps dominates the denominator. The options are template flags, so no
// branch sits in the loop.
template <bool kL2, bool kDecoupled, bool kAmsgrad, class T>
void adam_block(int64_t n, const AdamCoeffs<T>& c, T* p, const T* g, T* m, T* v, T* vmax) {
  using Array = Eigen::Array<T, Eigen::Dynamic, 1>;
  Eigen::Map<Array> P(p, n), Mo(m, n), V(v, n);
  T l2_buf[kL2 ? kBlock : 1];
  Eigen::Map<const Array> G(g, n);
  if (kL2) Eigen::Map<Array>(l2_buf, n) = G + c.wd * P;
  Eigen::Map<const Array> Gk(kL2 ? l2_buf : g, n);
  Mo = c.b1 * Mo + c.c1 * Gk;
  V = c.b2 * V + c.c2 * Gk * Gk;
  if (kAmsgrad) Eigen::Map<Array>(vmax, n) = Eigen::Map<Array>(vmax, n).max(V);
  Eigen::Map<const Array> Vk(kAmsgrad ? vmax : v, n);
  const auto step = c.lr_step * (Mo / (Vk.sqrt() / c.bc2s + c.eps));
  if (kDecoupled) P = P * c.decay - step;
  else P -= step;
}

// Calls f(std::true_type) or f(std::false_type).
template <class F>
void with_flag(bool on, const F& f) {
  if (on) f(std::true_type{}); else f(std::false_type{});
}
}  // namespace

Adam::Adam(std::vector<ParamGroup> groups, const AdamOptions& options, bool decoupled, const char* who)
    : Optimizer(std::move(groups), options.lr, options.weight_decay, who), opt_(options), decoupled_(decoupled),
      state_(params_.size()) {
  GEOGRAD_CHECK(opt_.beta1 >= 0 && opt_.beta1 < 1, who_, ": invalid beta1 ", opt_.beta1, " (need 0 <= beta1 < 1)");
  GEOGRAD_CHECK(opt_.beta2 >= 0 && opt_.beta2 < 1, who_, ": invalid beta2 ", opt_.beta2, " (need 0 <= beta2 < 1)");
  GEOGRAD_CHECK(opt_.eps >= 0, who_, ": invalid eps ", opt_.eps);
}

void Adam::step() {
  NoGradGuard no_grad;
  for (const Group& group : groups_)
    for (size_t i = group.begin; i < group.end; ++i) {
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
      dispatch_floating(param.dtype(), who_, [&](auto zero) {
        using T = decltype(zero);
        // 1 - beta in double, then rounded once (float(1) - float(0.999) is off by 1e-5 relative).
        const AdamCoeffs<T> c{T(opt_.beta1), T(opt_.beta2), T(1 - opt_.beta1), T(1 - opt_.beta2), T(opt_.eps),
                              T(group.weight_decay), T(group.lr / (1 - std::pow(opt_.beta1, t))),
                              T(std::sqrt(1 - std::pow(opt_.beta2, t))), T(1 - group.lr * group.weight_decay)};
        T* p = param.data<T>();
        const T* pg = g.data<T>();
        T *m = s.m.data<T>(), *v = s.v.data<T>(), *vmax = opt_.amsgrad ? s.vmax.data<T>() : nullptr;
        const bool decay = group.weight_decay != 0;
        with_flag(decay && !decoupled_, [&](auto l2) {
          with_flag(decay && decoupled_, [&](auto dec) {
            with_flag(opt_.amsgrad, [&](auto ams) {
              const int64_t n = param.numel(), blocks = (n + kBlock - 1) / kBlock;
              parallel_for(blocks, kOptimGrain / kBlock, [&](int64_t b0, int64_t b1) {
                for (int64_t blk = b0; blk < b1; ++blk) {
                  const int64_t k = blk * kBlock;
                  adam_block<decltype(l2)::value, decltype(dec)::value, decltype(ams)::value>(
                      std::min(kBlock, n - k), c, p + k, pg + k, m + k, v + k, vmax ? vmax + k : nullptr);
                }
              });
            });
          });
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
