#pragma once
// Containers whose children are named by position ("0", "1", ...), as PyTorch's
// nn.Sequential and nn.ModuleList are, so "down.0.conv.weight" style names match.
//   Sequential: a Layer running its layers in order.
//   ModuleList: holds any modules; the owner decides how to call them.
#include <memory>
#include <string>
#include <vector>

#include "geograd/nn/module.h"

namespace geograd::nn {

template <class Item, class Base>
class IndexedModules : public Base {
 public:
  template <class M>
  std::shared_ptr<M> push_back(std::shared_ptr<M> m) {
    this->register_module(std::to_string(items_.size()), m);
    items_.push_back(m);
    return m;
  }
  template <class M, class... Args>
  std::shared_ptr<M> emplace_back(Args&&... args) {
    return push_back(std::make_shared<M>(std::forward<Args>(args)...));
  }
  size_t size() const { return items_.size(); }
  const std::shared_ptr<Item>& operator[](size_t i) const {
    GEOGRAD_CHECK(i < items_.size(), "module index ", i, " out of range (", items_.size(), " modules)");
    return items_[i];
  }
  // Entry i as its concrete type; throws if it is another type.
  template <class M>
  std::shared_ptr<M> at(size_t i) const {
    auto m = std::dynamic_pointer_cast<M>((*this)[i]);
    GEOGRAD_CHECK(m != nullptr, "module ", i, " is not of the requested type");
    return m;
  }

 protected:
  std::vector<std::shared_ptr<Item>> items_;
};

class ModuleList : public IndexedModules<Module, Module> {};

class Sequential : public IndexedModules<Layer, Layer> {
 public:
  Sequential() = default;
  explicit Sequential(const std::vector<std::shared_ptr<Layer>>& layers) {
    for (const auto& l : layers) push_back(l);
  }
  Tensor forward(const Tensor& x) override {
    Tensor y = x;
    for (const auto& layer : items_) y = layer->forward(y);
    return y;
  }
};

}  // namespace geograd::nn
