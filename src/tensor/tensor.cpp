#include "geograd/tensor/tensor.h"

#include <algorithm>
#include <sstream>

#include "geograd/core/random.h"
#include "geograd/tensor/allocator.h"

namespace geograd {

Buffer::Buffer(size_t bytes) : data_(cached_alloc(bytes)), bytes_(bytes) {}
Buffer::~Buffer() { cached_free(data_, bytes_); }

Shape broadcast_shapes(const Shape& a, const Shape& b, const char* op) {
  const int r = std::max(a.rank(), b.rank());
  std::vector<int64_t> out(r);
  for (int i = 0; i < r; ++i) {
    const int ia = a.rank() - r + i, ib = b.rank() - r + i;
    const int64_t da = ia >= 0 ? a[ia] : 1, db = ib >= 0 ? b[ib] : 1;
    GEOGRAD_CHECK_SHAPE(da == db || da == 1 || db == 1, op, ": shapes ", a.str(), " and ", b.str(),
                        " do not broadcast");
    out[i] = da == 1 ? db : da;
  }
  return Shape(out);
}

Tensor Tensor::empty(const Shape& shape, DType dtype) {
  auto impl = std::make_shared<TensorImpl>();
  impl->buffer = std::make_shared<Buffer>(static_cast<size_t>(shape.numel()) * dtype_size(dtype));
  impl->shape = shape;
  impl->dtype = dtype;
  return Tensor(std::move(impl));
}

Tensor Tensor::zeros(const Shape& shape, DType dtype) {
  Tensor t = empty(shape, dtype);
  std::memset(t.raw_data(), 0, t.nbytes());
  return t;
}

Tensor Tensor::full(const Shape& shape, double value, DType dtype) {
  Tensor t = empty(shape, dtype);
  t.fill(value);
  return t;
}

namespace {
template <class F>
void fill_each(Tensor& t, F&& f) {
  switch (t.dtype()) {
    case DType::F32: { float* p = t.data<float>(); for (int64_t i = 0; i < t.numel(); ++i) p[i] = static_cast<float>(f(i)); break; }
    case DType::F64: { double* p = t.data<double>(); for (int64_t i = 0; i < t.numel(); ++i) p[i] = f(i); break; }
    case DType::I32: { int32_t* p = t.data<int32_t>(); for (int64_t i = 0; i < t.numel(); ++i) p[i] = static_cast<int32_t>(f(i)); break; }
    case DType::I64: { int64_t* p = t.data<int64_t>(); for (int64_t i = 0; i < t.numel(); ++i) p[i] = static_cast<int64_t>(f(i)); break; }
  }
}
template <class T>
double value_at(const Tensor& t, int64_t i) { return static_cast<double>(t.data<T>()[i]); }
double value_at(const Tensor& t, int64_t i) {
  switch (t.dtype()) {
    case DType::F32: return value_at<float>(t, i);
    case DType::F64: return value_at<double>(t, i);
    case DType::I32: return value_at<int32_t>(t, i);
    case DType::I64: return value_at<int64_t>(t, i);
  }
  return 0;
}
}  // namespace

void Tensor::fill(double value) { fill_each(*this, [value](int64_t) { return value; }); }

Tensor Tensor::arange(int64_t n, DType dtype) {
  Tensor t = empty(Shape{n}, dtype);
  fill_each(t, [](int64_t i) { return static_cast<double>(i); });
  return t;
}

Tensor Tensor::uniform(const Shape& shape, double lo, double hi, DType dtype) {
  Tensor t = empty(shape, dtype);
  Rng& rng = global_rng();
  fill_each(t, [&](int64_t) { return rng.uniform(lo, hi); });
  return t;
}

Tensor Tensor::normal(const Shape& shape, double mean, double stddev, DType dtype) {
  Tensor t = empty(shape, dtype);
  Rng& rng = global_rng();
  fill_each(t, [&](int64_t) { return rng.normal(mean, stddev); });
  return t;
}

double Tensor::item() const {
  GEOGRAD_CHECK_SHAPE(numel() == 1, "item(): tensor of shape ", shape().str(), " has ", numel(),
                      " elements, not 1");
  return value_at(*this, 0);
}

Tensor Tensor::clone() const {
  Tensor t = empty(shape(), dtype());
  std::memcpy(t.raw_data(), raw_data(), nbytes());
  return t;
}

Tensor Tensor::to(DType target) const {
  if (target == dtype()) return clone();
  Tensor t = empty(shape(), target);
  const Tensor& src = *this;
  fill_each(t, [&src](int64_t i) { return value_at(src, i); });
  return t;
}

void Tensor::copy_from(const Tensor& src) {
  GEOGRAD_CHECK_SHAPE(src.shape() == shape() && src.dtype() == dtype(), "copy_from: source ",
                      src.shape().str(), " ", dtype_name(src.dtype()), " does not match ", shape().str(),
                      " ", dtype_name(dtype()));
  std::memcpy(raw_data(), src.raw_data(), nbytes());
}

Tensor& Tensor::set_requires_grad(bool on) {
  GEOGRAD_CHECK(!on || is_floating(dtype()), "only floating-point tensors can require grad, this one is ",
                dtype_name(dtype()));
  impl_->requires_grad = on;
  return *this;
}

Tensor Tensor::detach() const {
  auto impl = std::make_shared<TensorImpl>();
  impl->buffer = impl_->buffer;
  impl->offset = impl_->offset;
  impl->shape = impl_->shape;
  impl->dtype = impl_->dtype;
  return Tensor(std::move(impl));
}

Tensor Tensor::view_as_shape(const Shape& s) const {
  GEOGRAD_CHECK_SHAPE(s.numel() == numel(), "reshape: cannot view ", shape().str(), " as ", s.str());
  Tensor t = detach();
  t.impl_->shape = s;
  return t;
}

std::string to_string(const Tensor& t) {
  std::ostringstream s;
  s << "Tensor" << t.shape().str() << " " << dtype_name(t.dtype()) << " [";
  const int64_t n = std::min<int64_t>(t.numel(), 8);
  for (int64_t i = 0; i < n; ++i) s << (i ? ", " : "") << value_at(t, i);
  if (t.numel() > n) s << ", ...";
  return s.str() + "]";
}

}  // namespace geograd
