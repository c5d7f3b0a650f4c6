#include "geograd/optim/optimizer.h"

#include <cmath>
#include <set>

namespace geograd::optim {

std::vector<ParamGroup> decay_groups(const std::vector<Tensor>& params, double weight_decay) {
  ParamGroup decay, no_decay;
  decay.weight_decay = weight_decay;
  no_decay.weight_decay = 0.0;
  for (const Tensor& p : params) {
    GEOGRAD_CHECK(p.defined(), "decay_groups: undefined parameter");
    (p.dim() >= 2 ? decay : no_decay).params.push_back(p);
  }
  return {decay, no_decay};
}

namespace {
void check_lr(const char* who, size_t g, double lr) {
  GEOGRAD_CHECK(std::isfinite(lr) && lr >= 0, who, ": invalid learning rate ", lr, " for parameter group ", g);
}
}  // namespace

Optimizer::Optimizer(std::vector<ParamGroup> groups, double lr, double weight_decay, const char* who) : who_(who) {
  GEOGRAD_CHECK(std::isfinite(weight_decay) && weight_decay >= 0, who_, ": invalid weight_decay ", weight_decay);
  for (size_t g = 0; g < groups.size(); ++g) {
    Group group{params_.size(), 0, groups[g].lr.value_or(lr), groups[g].weight_decay.value_or(weight_decay)};
    check_lr(who_, g, group.lr);
    GEOGRAD_CHECK(std::isfinite(group.weight_decay) && group.weight_decay >= 0, who_, ": invalid weight_decay ",
                  group.weight_decay, " for parameter group ", g);
    for (Tensor& p : groups[g].params) params_.push_back(std::move(p));
    group.end = params_.size();
    groups_.push_back(group);
  }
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

double Optimizer::lr() const { return groups_.empty() ? 0.0 : groups_[0].lr; }

void Optimizer::set_lr(double lr) {
  for (size_t g = 0; g < groups_.size(); ++g) set_group_lr(g, lr);
}

const Optimizer::Group& Optimizer::group(size_t g) const {
  GEOGRAD_CHECK(g < groups_.size(), who_, ": no parameter group ", g, " (there are ", groups_.size(), ")");
  return groups_[g];
}

void Optimizer::set_group_lr(size_t g, double lr) {
  group(g);
  check_lr(who_, g, lr);
  groups_[g].lr = lr;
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
