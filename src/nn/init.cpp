#include "geograd/nn/init.h"

#include <cmath>

#include "geograd/core/random.h"

namespace geograd::nn::init {

namespace {
// Fills t[i] = draw() in index order, whatever the dtype.
template <class Draw>
void fill_with(Tensor& t, const char* who, const Draw& draw) {
  GEOGRAD_CHECK(t.defined(), "init::", who, ": tensor is undefined");
  dispatch_floating(t.dtype(), who, [&](auto zero) {
    using T = decltype(zero);
    T* p = t.data<T>();
    for (int64_t i = 0; i < t.numel(); ++i) p[i] = static_cast<T>(draw());
  });
}

double fan_of(const Tensor& t, FanMode mode, const char* who) {
  GEOGRAD_CHECK(t.defined(), "init::", who, ": tensor is undefined");
  const Fans f = fans(t.shape());
  const int64_t fan = mode == FanMode::FanIn ? f.in : f.out;
  GEOGRAD_CHECK(fan > 0, "init::", who, ": zero fan for a tensor of shape ", t.shape().str());
  return static_cast<double>(fan);
}

double xavier_std(const Tensor& t, double gain, const char* who) {
  GEOGRAD_CHECK(t.defined(), "init::", who, ": tensor is undefined");
  const Fans f = fans(t.shape());
  GEOGRAD_CHECK(f.in + f.out > 0, "init::", who, ": zero fans for a tensor of shape ", t.shape().str());
  return gain * std::sqrt(2.0 / static_cast<double>(f.in + f.out));
}
}  // namespace

double calculate_gain(const std::string& nonlinearity, double a) {
  if (nonlinearity == "linear" || nonlinearity == "identity" || nonlinearity == "sigmoid" ||
      nonlinearity.rfind("conv", 0) == 0)
    return 1.0;
  if (nonlinearity == "tanh") return 5.0 / 3.0;
  if (nonlinearity == "relu") return std::sqrt(2.0);
  if (nonlinearity == "leaky_relu") return std::sqrt(2.0 / (1.0 + a * a));
  if (nonlinearity == "selu") return 0.75;
  GEOGRAD_CHECK(false, "init::calculate_gain: unknown nonlinearity '", nonlinearity,
                "' (linear, conv*, sigmoid, tanh, relu, leaky_relu, selu)");
  return 0;
}

Fans fans(const Shape& s) {
  GEOGRAD_CHECK_SHAPE(s.rank() >= 2, "init: fan in/out need a tensor of rank >= 2, got shape ", s.str());
  const int64_t receptive = s.prod(2, s.rank());
  return {s[1] * receptive, s[0] * receptive};
}

void kaiming_uniform(Tensor& t, double a, FanMode mode, const std::string& nonlinearity) {
  const double bound = calculate_gain(nonlinearity, a) * std::sqrt(3.0 / fan_of(t, mode, "kaiming_uniform"));
  uniform(t, -bound, bound);
}

void kaiming_normal(Tensor& t, double a, FanMode mode, const std::string& nonlinearity) {
  normal(t, 0.0, calculate_gain(nonlinearity, a) / std::sqrt(fan_of(t, mode, "kaiming_normal")));
}

void xavier_uniform(Tensor& t, double gain) {
  const double bound = std::sqrt(3.0) * xavier_std(t, gain, "xavier_uniform");
  uniform(t, -bound, bound);
}

void xavier_normal(Tensor& t, double gain) { normal(t, 0.0, xavier_std(t, gain, "xavier_normal")); }

void uniform(Tensor& t, double lo, double hi) {
  GEOGRAD_CHECK(lo <= hi, "init::uniform: lower bound ", lo, " above upper bound ", hi);
  Rng& rng = global_rng();
  fill_with(t, "uniform", [&] { return rng.uniform(lo, hi); });
}

void normal(Tensor& t, double mean, double stddev) {
  GEOGRAD_CHECK(stddev >= 0, "init::normal: negative standard deviation ", stddev);
  Rng& rng = global_rng();
  fill_with(t, "normal", [&] { return rng.normal(mean, stddev); });
}

void constant(Tensor& t, double value) {
  fill_with(t, "constant", [value] { return value; });
}

}  // namespace geograd::nn::init
