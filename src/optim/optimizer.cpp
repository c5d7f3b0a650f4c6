#include "geograd/optim/optimizer.h"

#include <cmath>
#include <set>

namespace geograd::optim {

Optimizer::Optimizer(std::vector<Tensor> params, double lr, const char* who)
    : params_(std::move(params)), lr_(0), who_(who) {
  set_lr(lr);
  std::set<const TensorImpl*> seen;
  for (size_t i = 0; i < params_.size(); ++i) {
    const Tensor& p = params_[i];
    GEOGRAD_CHECK(p.defined(), who_, ": parameter ", i, " is undefined");
    GEOGRAD_CHECK(is_floating(p.dtype()), who_, ": parameter ", i, " is ", dtype_name(p.dtype()),
                  ", not a floating-point tensor");
    GEOGRAD_CHECK(p.is_leaf(), who_, ": parameter ", i, " is not a leaf tensor (it was computed by an op)");
    GEOGRAD_CHECK(seen.insert(p.impl().get()).second, who_, ": parameter ", i,
                  " appears twice in the list (it would be updated twice per step)");
  }
}

void Optimizer::set_lr(double lr) {
  GEOGRAD_CHECK(std::isfinite(lr) && lr >= 0, who_, ": invalid learning rate ", lr);
  lr_ = lr;
}

void Optimizer::zero_grad() {
  for (auto& p : params_) p.zero_grad();
}

Tensor Optimizer::grad_of(size_t i) const {
  const Tensor& p = params_[i];
  Tensor g = p.grad();
  if (!g.defined()) return g;
  GEOGRAD_CHECK_SHAPE(g.shape() == p.shape() && g.dtype() == p.dtype(), who_, ": gradient of parameter ", i,
                      " is ", g.shape().str(), " ", dtype_name(g.dtype()), ", parameter is ", p.shape().str(),
                      " ", dtype_name(p.dtype()));
  return g;
}

Tensor Optimizer::state_entry(const std::map<std::string, Tensor>& state, const std::string& name, const Shape& shape,
                              DType dtype) const {
  const auto it = state.find(name);
  GEOGRAD_CHECK(it != state.end(), who_, " state: missing entry '", name, "'");
  GEOGRAD_CHECK_SHAPE(it->second.shape() == shape && it->second.dtype() == dtype, who_, " state: '", name, "' is ",
                      it->second.shape().str(), " ", dtype_name(it->second.dtype()), ", expected ", shape.str(), " ",
                      dtype_name(dtype));
  return it->second.clone();
}

void Optimizer::check_state_names(const std::map<std::string, Tensor>& state,
                                  const std::vector<std::string>& known) const {
  const std::set<std::string> k(known.begin(), known.end());
  for (const auto& [name, t] : state)
    GEOGRAD_CHECK(k.count(name), who_, " state: unexpected entry '", name, "' (was it saved by another optimiser "
                  "or for other parameters?)");
}

}  // namespace geograd::optim
