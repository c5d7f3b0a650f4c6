#pragma once
// Parameter initialisers with torch.nn.init's formulas, filling a float tensor in
// place from geograd::global_rng() (so manual_seed() makes them reproducible).
//
// Fans follow torch for a weight of shape (out, in, k...): fan_in = in * prod(k),
// fan_out = out * prod(k). A channels-last linear weight is (Cout, Cin) and the
// neighbour-major gather_linear weight (Cout, K*Cin), so fan_in is its second dim.
#include <string>

#include "geograd/tensor/tensor.h"

namespace geograd::nn::init {

enum class FanMode { FanIn, FanOut };

// torch.nn.init.calculate_gain: "linear", "conv1d", "sigmoid" -> 1, "tanh" -> 5/3,
// "relu" -> sqrt(2), "leaky_relu" -> sqrt(2 / (1 + a^2)), "selu" -> 3/4.
double calculate_gain(const std::string& nonlinearity, double a = 0.0);

struct Fans {
  int64_t in, out;
};
Fans fans(const Shape& weight_shape);  // needs rank >= 2

// U(-b, b), b = gain * sqrt(3 / fan), gain = calculate_gain(nonlinearity, a).
void kaiming_uniform(Tensor& t, double a = 0.0, FanMode mode = FanMode::FanIn,
                     const std::string& nonlinearity = "leaky_relu");
// N(0, std^2), std = gain / sqrt(fan).
void kaiming_normal(Tensor& t, double a = 0.0, FanMode mode = FanMode::FanIn,
                    const std::string& nonlinearity = "leaky_relu");
// U(-b, b), b = gain * sqrt(6 / (fan_in + fan_out)).
void xavier_uniform(Tensor& t, double gain = 1.0);
// N(0, std^2), std = gain * sqrt(2 / (fan_in + fan_out)).
void xavier_normal(Tensor& t, double gain = 1.0);

void uniform(Tensor& t, double lo = 0.0, double hi = 1.0);
void normal(Tensor& t, double mean = 0.0, double stddev = 1.0);  // DCGAN-style N(0, 0.02): normal(t, 0, 0.02)
void constant(Tensor& t, double value);
inline void zeros(Tensor& t) { constant(t, 0.0); }
inline void ones(Tensor& t) { constant(t, 1.0); }

}  // namespace geograd::nn::init
