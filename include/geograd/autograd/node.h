#pragma once
// A recorded op in the autograd graph. OpNode<Op> keeps the op struct itself,
// whose forward() saved what its backward() needs; release() drops those saved
// tensors and the links to the inputs once backward has used them.
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "geograd/tensor/tensor.h"

namespace geograd {

// Which inputs of a node want a gradient (bit i for input i).
class Needs {
 public:
  explicit Needs(uint64_t bits = 0) : bits_(bits) {}
  bool operator[](int i) const { return (bits_ >> i) & 1u; }

 private:
  uint64_t bits_;
};

class Node {
 public:
  Node();
  virtual ~Node() = default;
  virtual const char* name() const = 0;
  // Gradient for each input given the gradient of the output; an input that
  // needs none may get an undefined Tensor.
  virtual std::vector<Tensor> backward(const Tensor& grad_out, Needs needs) = 0;
  void release() {
    drop_saved();
    inputs.clear();
    released = true;
  }

  // One entry per op input: null where the input does not require grad.
  std::vector<std::shared_ptr<TensorImpl>> inputs;
  Shape out_shape;
  bool released = false;

  // Nodes ever created in this process (the no-grad test reads it).
  static int64_t total_created();

 protected:
  virtual void drop_saved() = 0;
  // Drops the links to the inputs without recursing down long chains: a node
  // whose last owner is this one is handed to the outermost teardown on this
  // thread, which destroys the chain in a loop (deep graphs would overflow the
  // stack through nested destructors otherwise).
  void teardown_inputs();
};

template <class Op>
class OpNode final : public Node {
 public:
  explicit OpNode(Op op) : op_(std::move(op)) {}
  ~OpNode() override {
    drop_saved();  // saved inputs are also in `inputs`, so this frees no chain
    teardown_inputs();
  }
  const char* name() const override { return Op::name; }
  std::vector<Tensor> backward(const Tensor& grad_out, Needs needs) override {
    return op_.backward(grad_out, needs);
  }

 private:
  void drop_saved() override { op_ = Op{}; }
  Op op_;
};

}  // namespace geograd
