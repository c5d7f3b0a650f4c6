#pragma once
// Activation layers (no parameters; any shape in, same shape out). One module
// class driven by a small spec, so configs and MLPOptions can name an activation.
#include <string>

#include "geograd/nn/module.h"

namespace geograd::nn {

enum class ActivationKind { Identity, Relu, LeakyRelu, Elu, Gelu, Sigmoid, Tanh, Softplus };

struct ActivationSpec {
  ActivationKind kind = ActivationKind::Relu;
  double negative_slope = 0.01;  // LeakyRelu (torch's default; DGCNN uses 0.2)
  double alpha = 1.0;            // Elu
};

// "identity", "relu", "leaky_relu", "elu", "gelu", "sigmoid", "tanh", "softplus".
ActivationKind parse_activation(const std::string& name);
const char* activation_name(ActivationKind kind);
Tensor activate(const Tensor& x, const ActivationSpec& spec);

class Activation : public Layer {
 public:
  explicit Activation(ActivationSpec spec = {}) : spec(spec) {}
  explicit Activation(ActivationKind kind) { spec.kind = kind; }
  Tensor forward(const Tensor& x) override { return activate(x, spec); }
  ActivationSpec spec;
};

}  // namespace geograd::nn
