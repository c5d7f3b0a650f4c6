#pragma once
// record(): runs an op's forward and, when grad mode is on and some input
// requires grad, attaches an OpNode holding the op so backward can find it.
//
// The op pattern (one struct per op, forward and backward side by side):
//   struct Mul {
//     static constexpr const char* name = "mul";
//     Tensor a, b;                                   // saved by forward
//     Tensor forward(const Tensor& a, const Tensor& b);
//     std::vector<Tensor> backward(const Tensor& g, Needs needs);   // one per input
//   };
// Every op must be listed in its layer's ops.def (ops/ops.def here, mesh/ops.def,
// points/ops.def, recon/ops.def, spectral/ops.def); record() refuses one that is not, so the gradcheck test, which
// gathers those lists, sees every op. Forward must save its own output only as
// out.detach() (the output owns the node: saving it attached is a cycle).
#include <type_traits>
#include <vector>

#include "geograd/autograd/grad_mode.h"
#include "geograd/autograd/node.h"

namespace geograd {
template <class Op> struct is_registered_op : std::false_type {};
}  // namespace geograd

// Registers op struct geograd::ops::T. A layer applies it to each line of its ops.def
// in one header (at global scope), which its op headers include instead of this one.
#define GEOGRAD_REGISTER_OP(T)    \
  namespace geograd::ops {        \
  struct T;                       \
  }                               \
  template <>                     \
  struct geograd::is_registered_op<geograd::ops::T> : std::true_type {};

#define GEOGRAD_OP(T) GEOGRAD_REGISTER_OP(T)
#include "geograd/ops/ops.def"
#undef GEOGRAD_OP

namespace geograd {
namespace detail {
inline void attach(Tensor& out, std::shared_ptr<Node> node, std::vector<std::shared_ptr<TensorImpl>> inputs) {
  node->inputs = std::move(inputs);
  node->out_shape = out.shape();
  out.impl()->grad_fn = std::move(node);
  out.impl()->requires_grad = true;
}
inline std::shared_ptr<TensorImpl> tracked(const Tensor& t) {
  return t.defined() && t.requires_grad() ? t.impl() : nullptr;
}
}  // namespace detail

template <class Op, class... Ts>
Tensor record(Op op, const Ts&... inputs) {
  static_assert(is_registered_op<Op>::value, "list this op in its layer's ops.def");
  const bool track = grad_enabled() && ((inputs.defined() && inputs.requires_grad()) || ...);
  Tensor out = op.forward(inputs...);
  if (track) detail::attach(out, std::make_shared<OpNode<Op>>(std::move(op)), {detail::tracked(inputs)...});
  return out;
}

// For ops over a list of tensors (concat).
template <class Op>
Tensor record_list(Op op, const std::vector<Tensor>& inputs) {
  static_assert(is_registered_op<Op>::value, "list this op in its layer's ops.def");
  bool track = false;
  if (grad_enabled())
    for (const auto& t : inputs) track = track || t.requires_grad();
  Tensor out = op.forward(inputs);
  if (track) {
    std::vector<std::shared_ptr<TensorImpl>> tracked;
    for (const auto& t : inputs) tracked.push_back(detail::tracked(t));
    detail::attach(out, std::make_shared<OpNode<Op>>(std::move(op)), std::move(tracked));
  }
  return out;
}

}  // namespace geograd
