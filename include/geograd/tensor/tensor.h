#pragma once
// Tensor: a cheap, shared handle to a contiguous row-major buffer with a shape and
// a dtype, plus the autograd bookkeeping (requires_grad, accumulated grad, and the
// node that produced it). Copying a Tensor copies the handle, not the data.
// Differentiable ops live in geograd/ops/; this header only creates, inspects and
// copies tensors.
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "geograd/tensor/dtype.h"
#include "geograd/tensor/shape.h"

namespace geograd {

class Node;

// An owned, aligned block from the caching allocator.
class Buffer {
 public:
  explicit Buffer(size_t bytes);
  ~Buffer();
  Buffer(const Buffer&) = delete;
  Buffer& operator=(const Buffer&) = delete;
  void* data() const { return data_; }
  size_t bytes() const { return bytes_; }

 private:
  void* data_;
  size_t bytes_;
};

class Tensor;

struct TensorImpl {
  std::shared_ptr<Buffer> buffer;
  size_t offset = 0;  // bytes into buffer (reshape shares the buffer)
  Shape shape;
  DType dtype = DType::F32;
  bool requires_grad = false;
  std::shared_ptr<TensorImpl> grad;  // accumulated by backward() on leaves
  std::shared_ptr<Node> grad_fn;     // null for leaves
};

class Tensor {
 public:
  Tensor() = default;
  explicit Tensor(std::shared_ptr<TensorImpl> impl) : impl_(std::move(impl)) {}

  // --- creation (no graph) ---
  static Tensor empty(const Shape& shape, DType dtype = DType::F32);
  static Tensor zeros(const Shape& shape, DType dtype = DType::F32);
  static Tensor full(const Shape& shape, double value, DType dtype = DType::F32);
  static Tensor ones(const Shape& shape, DType dtype = DType::F32) { return full(shape, 1.0, dtype); }
  static Tensor scalar(double value, DType dtype = DType::F32) { return full(Shape{}, value, dtype); }
  template <class T>
  static Tensor from_vector(const std::vector<T>& values, const Shape& shape) {
    GEOGRAD_CHECK_SHAPE(static_cast<int64_t>(values.size()) == shape.numel(), "from_vector: ",
                        values.size(), " values do not fill shape ", shape.str());
    Tensor t = empty(shape, dtype_of<T>::value);
    if (!values.empty()) std::memcpy(t.raw_data(), values.data(), values.size() * sizeof(T));
    return t;
  }
  // 0, 1, ..., n-1
  static Tensor arange(int64_t n, DType dtype = DType::F32);
  // Uniform in [lo, hi) and normal(mean, std) from the global generator.
  static Tensor uniform(const Shape& shape, double lo, double hi, DType dtype = DType::F32);
  static Tensor normal(const Shape& shape, double mean, double stddev, DType dtype = DType::F32);

  // --- inspection ---
  bool defined() const { return impl_ != nullptr; }
  const Shape& shape() const { return impl_->shape; }
  int dim() const { return impl_->shape.rank(); }
  int64_t size(int d) const { return impl_->shape.at(d); }
  int64_t numel() const { return impl_->shape.numel(); }
  DType dtype() const { return impl_->dtype; }
  size_t nbytes() const { return static_cast<size_t>(numel()) * dtype_size(dtype()); }
  void* raw_data() const { return static_cast<char*>(impl_->buffer->data()) + impl_->offset; }
  template <class T>
  T* data() const {
    GEOGRAD_CHECK_SHAPE(dtype_of<T>::value == dtype(), "tensor holds ", dtype_name(dtype()),
                        ", accessed as ", dtype_name(dtype_of<T>::value));
    return static_cast<T*>(raw_data());
  }
  // The single value of a one-element tensor, converted to double.
  double item() const;
  template <class T>
  std::vector<T> to_vector() const {
    const T* p = data<T>();
    return std::vector<T>(p, p + numel());
  }

  // --- copies and conversions (no graph) ---
  Tensor clone() const;
  Tensor to(DType dtype) const;
  void copy_from(const Tensor& src);  // same shape and dtype, copies the values
  void fill(double value);

  // --- autograd ---
  bool requires_grad() const { return impl_->requires_grad; }
  Tensor& set_requires_grad(bool on = true);
  bool is_leaf() const { return impl_->grad_fn == nullptr; }
  Tensor grad() const { return Tensor(impl_->grad); }
  void set_grad(const Tensor& g) { impl_->grad = g.impl_; }
  void zero_grad() { impl_->grad.reset(); }
  // Same values, cut off from the graph.
  Tensor detach() const;
  // Reverse-mode pass from this tensor; a non-scalar tensor needs a seed gradient.
  void backward(const Tensor& seed = Tensor()) const;

  const std::shared_ptr<TensorImpl>& impl() const { return impl_; }
  // Same storage, new shape of equal numel (no copy, no graph; ops/reshape is the
  // differentiable version).
  Tensor view_as_shape(const Shape& shape) const;

 private:
  std::shared_ptr<TensorImpl> impl_;
};

std::string to_string(const Tensor& t);

}  // namespace geograd
