#pragma once
// Module: the unit a network is built from. It owns named parameters (trained
// tensors, requires_grad on), named buffers (state that is saved but not trained,
// e.g. BatchNorm's running statistics) and named child modules, and walks them
// with PyTorch's dotted names ("down.0.conv.weight") so a checkpoint maps onto a
// PyTorch state_dict one to one.
//
// Ownership: a parent holds its children through std::shared_ptr (a model is a
// tree; callers may keep a typed pointer to a child, e.g. the encoder of a
// U-Net). Parameters and buffers are Tensor handles: register_parameter() returns
// the handle it stored, and a layer keeps that same handle as a member, so both
// see one TensorImpl. Everything that changes a module's tensors afterwards
// (load_state, to, optimisers) therefore writes into the existing TensorImpl and
// never swaps it, which keeps every handle valid.
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "geograd/tensor/tensor.h"

namespace geograd::nn {

using NamedTensors = std::vector<std::pair<std::string, Tensor>>;

// What load_state() found; a strict load throws instead of returning either list non-empty.
struct LoadResult {
  std::vector<std::string> missing;     // in the model, not in the state
  std::vector<std::string> unexpected;  // in the state, not in the model
};

class Module {
 public:
  Module() = default;
  virtual ~Module() = default;
  Module(const Module&) = delete;
  Module& operator=(const Module&) = delete;

  // Recursive, in registration order: own tensors first, then each child's with
  // "child." prefixed.
  NamedTensors named_parameters() const;
  NamedTensors named_buffers() const;
  std::vector<Tensor> parameters() const;
  int64_t num_parameters() const;  // total element count
  const std::vector<std::pair<std::string, std::shared_ptr<Module>>>& named_children() const {
    return children_;
  }

  // Calls fn on this module, then on every descendant, depth first in
  // registration order (torch's Module.apply).
  void apply(const std::function<void(Module&)>& fn);

  // Training mode (dropout active, batch statistics) propagates to all children;
  // a child registered later takes its parent's current mode.
  void train(bool on = true);
  void eval() { train(false); }
  bool is_training() const { return training_; }

  void zero_grad();
  // Converts every floating parameter and buffer to `dtype` in place (integer
  // buffers such as num_batches_tracked keep theirs); gradients are dropped.
  void to(DType dtype);

  // Parameters and buffers by name (what a checkpoint stores).
  std::map<std::string, Tensor> state() const;
  // Copies values from `state` into the module's tensors, converting between
  // float dtypes if needed. Every tensor is checked before anything is written,
  // so a failed load leaves the module unchanged. Shape mismatches always throw
  // a ShapeError listing each one ("shape mismatch for conv2.weight: file
  // (64, 5), model (128, 5)"); missing or unexpected names (sorted) throw when
  // `strict`, otherwise they are skipped and reported.
  LoadResult load_state(const std::map<std::string, Tensor>& state, bool strict = true);

 protected:
  // Stores `t` (marked requires_grad) under `name` and returns the same handle.
  Tensor register_parameter(const std::string& name, Tensor t);
  Tensor register_buffer(const std::string& name, Tensor t);
  template <class M>
  std::shared_ptr<M> register_module(const std::string& name, std::shared_ptr<M> m) {
    add_child(name, m);
    return m;
  }

 private:
  void check_new_name(const std::string& name) const;
  void add_child(const std::string& name, std::shared_ptr<Module> m);
  template <class Get>
  void collect(const std::string& prefix, NamedTensors& out, const Get& get) const;

  NamedTensors params_, buffers_;
  std::vector<std::pair<std::string, std::shared_ptr<Module>>> children_;
  bool training_ = true;
};

// A module mapping one tensor to one tensor: what Sequential and MLP chain.
class Layer : public Module {
 public:
  virtual Tensor forward(const Tensor& x) = 0;
  Tensor operator()(const Tensor& x) { return forward(x); }
};

}  // namespace geograd::nn
