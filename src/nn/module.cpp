#include "geograd/nn/module.h"

#include <algorithm>
#include <set>


#include "geograd/autograd/grad_mode.h"

namespace geograd::nn {

namespace {
std::string join(const std::vector<std::string>& items, const char* sep) {
  std::string s;
  for (const auto& item : items) s += (s.empty() ? "" : sep) + item;
  return s;
}
}  // namespace

void Module::check_new_name(const std::string& name) const {
  GEOGRAD_CHECK(!name.empty() && name.find('.') == std::string::npos, "Module: invalid name '", name,
                "' (names must be non-empty and contain no '.')");
  auto taken = [&name](const auto& list) {
    for (const auto& entry : list)
      if (entry.first == name) return true;
    return false;
  };
  GEOGRAD_CHECK(!taken(params_) && !taken(buffers_) && !taken(children_), "Module: name '", name,
                "' is already registered");
}

Tensor Module::register_parameter(const std::string& name, Tensor t) {
  check_new_name(name);
  GEOGRAD_CHECK(t.defined(), "Module: parameter '", name, "' is undefined (do not register absent tensors)");
  t.set_requires_grad(true);
  params_.emplace_back(name, t);
  return t;
}

Tensor Module::register_buffer(const std::string& name, Tensor t) {
  check_new_name(name);
  GEOGRAD_CHECK(t.defined(), "Module: buffer '", name, "' is undefined (do not register absent tensors)");
  buffers_.emplace_back(name, t);
  return t;
}

void Module::add_child(const std::string& name, std::shared_ptr<Module> m) {
  check_new_name(name);
  GEOGRAD_CHECK(m != nullptr, "Module: child module '", name, "' is null");
  GEOGRAD_CHECK(m.get() != this, "Module: cannot register a module as its own child ('", name, "')");
  m->train(training_);
  children_.emplace_back(name, std::move(m));
}

template <class Get>
void Module::collect(const std::string& prefix, NamedTensors& out, const Get& get) const {
  for (const auto& [name, t] : get(*this)) out.emplace_back(prefix + name, t);
  for (const auto& [name, child] : children_) child->collect(prefix + name + ".", out, get);
}

NamedTensors Module::named_parameters() const {
  NamedTensors out;
  collect("", out, [](const Module& m) -> const NamedTensors& { return m.params_; });
  return out;
}

NamedTensors Module::named_buffers() const {
  NamedTensors out;
  collect("", out, [](const Module& m) -> const NamedTensors& { return m.buffers_; });
  return out;
}

std::vector<Tensor> Module::parameters() const {
  std::vector<Tensor> out;
  for (auto& [name, t] : named_parameters()) out.push_back(t);
  return out;
}

int64_t Module::num_parameters() const {
  int64_t n = 0;
  for (const auto& t : parameters()) n += t.numel();
  return n;
}

void Module::apply(const std::function<void(Module&)>& fn) {
  fn(*this);
  for (auto& [name, child] : children_) child->apply(fn);
}

void Module::train(bool on) {
  training_ = on;
  for (auto& [name, child] : children_) child->train(on);
}

void Module::zero_grad() {
  for (auto& t : parameters()) t.zero_grad();
}

void Module::to(DType dtype) {
  GEOGRAD_CHECK(is_floating(dtype), "Module::to: target dtype must be float32 or float64, got ",
                dtype_name(dtype));
  auto convert = [dtype](const Tensor& t) {
    if (!is_floating(t.dtype()) || t.dtype() == dtype) return;
    const Tensor c = t.to(dtype);
    TensorImpl& impl = *t.impl();  // rewrite in place: every handle to t sees the new values
    impl.buffer = c.impl()->buffer;
    impl.offset = c.impl()->offset;
    impl.dtype = dtype;
    impl.grad.reset();
  };
  for (auto& [name, t] : named_parameters()) convert(t);
  for (auto& [name, t] : named_buffers()) convert(t);
}

std::map<std::string, Tensor> Module::state() const {
  std::map<std::string, Tensor> out;
  for (auto& [name, t] : named_parameters()) out.emplace(name, t);
  for (auto& [name, t] : named_buffers()) out.emplace(name, t);
  return out;
}

LoadResult Module::load_state(const std::map<std::string, Tensor>& state, bool strict) {
  NamedTensors own = named_parameters();
  for (auto& entry : named_buffers()) own.push_back(entry);
  LoadResult result;
  std::vector<std::string> mismatches;
  std::vector<std::pair<Tensor, Tensor>> copies;  // (destination, source), written only after all checks
  for (const auto& [name, dst] : own) {
    auto found = state.find(name);
    if (found == state.end()) {
      result.missing.push_back(name);
      continue;
    }
    const Tensor& src = found->second;
    if (!src.defined())
      mismatches.push_back("tensor " + name + " is undefined in the state");
    else if (src.shape() != dst.shape())
      mismatches.push_back("shape mismatch for " + name + ": file " + src.shape().str() + ", model " +
                           dst.shape().str());
    else if (is_floating(src.dtype()) != is_floating(dst.dtype()))
      mismatches.push_back("dtype mismatch for " + name + ": file " + dtype_name(src.dtype()) + ", model " +
                           dtype_name(dst.dtype()) + " (integer and floating tensors do not convert)");
    else
      copies.emplace_back(dst, src);
  }
  GEOGRAD_CHECK_SHAPE(mismatches.empty(), "load_state: ", join(mismatches, "; "));
  std::set<std::string> own_names;
  for (const auto& entry : own) own_names.insert(entry.first);
  for (const auto& [name, t] : state)
    if (!own_names.count(name)) result.unexpected.push_back(name);
  std::sort(result.missing.begin(), result.missing.end());
  if (strict) {
    GEOGRAD_CHECK(result.missing.empty() && result.unexpected.empty(), "load_state: ",
                  result.missing.empty() ? "" : "missing tensors: " + join(result.missing, ", "),
                  !result.missing.empty() && !result.unexpected.empty() ? "; " : "",
                  result.unexpected.empty() ? "" : "unexpected tensors: " + join(result.unexpected, ", "));
  }
  NoGradGuard no_grad;
  for (auto& [dst, src] : copies) dst.copy_from(src.dtype() == dst.dtype() ? src : src.to(dst.dtype()));
  return result;
}

}  // namespace geograd::nn
