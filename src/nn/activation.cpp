#include "geograd/nn/activation.h"

#include "geograd/ops/elementwise.h"

namespace geograd::nn {

namespace {
constexpr ActivationKind kAllKinds[] = {ActivationKind::Identity, ActivationKind::Relu, ActivationKind::LeakyRelu,
                                        ActivationKind::Elu,      ActivationKind::Gelu, ActivationKind::Sigmoid,
                                        ActivationKind::Tanh,     ActivationKind::Softplus};
}

const char* activation_name(ActivationKind kind) {
  switch (kind) {
    case ActivationKind::Identity: return "identity";
    case ActivationKind::Relu: return "relu";
    case ActivationKind::LeakyRelu: return "leaky_relu";
    case ActivationKind::Elu: return "elu";
    case ActivationKind::Gelu: return "gelu";
    case ActivationKind::Sigmoid: return "sigmoid";
    case ActivationKind::Tanh: return "tanh";
    case ActivationKind::Softplus: return "softplus";
  }
  return "?";
}

ActivationKind parse_activation(const std::string& name) {
  std::string known;
  for (ActivationKind k : kAllKinds) {
    if (name == activation_name(k)) return k;
    known += (known.empty() ? "" : ", ") + std::string(activation_name(k));
  }
  GEOGRAD_CHECK(false, "unknown activation '", name, "' (known: ", known, ")");
  return ActivationKind::Identity;
}

Tensor activate(const Tensor& x, const ActivationSpec& spec) {
  switch (spec.kind) {
    case ActivationKind::Identity: return x;
    case ActivationKind::Relu: return relu(x);
    case ActivationKind::LeakyRelu: return leaky_relu(x, spec.negative_slope);
    case ActivationKind::Elu: return elu(x, spec.alpha);
    case ActivationKind::Gelu: return gelu(x);
    case ActivationKind::Sigmoid: return sigmoid(x);
    case ActivationKind::Tanh: return tanh(x);
    case ActivationKind::Softplus: return softplus(x);
  }
  return x;
}

}  // namespace geograd::nn
