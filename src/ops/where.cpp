#include "geograd/ops/where.h"

#include "geograd/ops/elementwise.h"

namespace geograd {
namespace ops {

namespace {
// t broadcast to shape s (a copy), or t itself when it already has that shape.
Tensor expand_to(const Tensor& t, const Shape& s) {
  if (t.shape() == s) return t;
  Tensor out = Tensor::empty(s, t.dtype());
  dispatch_floating(t.dtype(), "where", [&](auto zero) {
    using T = decltype(zero);
    kernels::broadcast_binary<T>(t, Tensor::zeros(Shape{}, t.dtype()), out, [](T v, T) { return v; });
  });
  return out;
}

// Whether `from` broadcasts to exactly `to`.
bool broadcasts_to(const Shape& from, const Shape& to) {
  if (from.rank() > to.rank()) return false;
  for (int i = 1; i <= from.rank(); ++i)
    if (from[from.rank() - i] != 1 && from[from.rank() - i] != to[to.rank() - i]) return false;
  return true;
}

template <class M, class T>
void fill_take(const Tensor& mask, T* take) {
  const M* m = mask.data<M>();
  for (int64_t i = 0; i < mask.numel(); ++i) take[i] = m[i] != M(0) ? T(1) : T(0);
}
}  // namespace

Tensor Where::forward(const Tensor& mask, const Tensor& a, const Tensor& b) {
  GEOGRAD_CHECK_SHAPE(mask.defined() && a.defined() && b.defined(), "where: mask, a and b must all be defined");
  check_same_dtype(a, b, name);
  const Shape& os = mask.shape();
  GEOGRAD_CHECK_SHAPE(broadcasts_to(a.shape(), os) && broadcasts_to(b.shape(), os), "where: a ", a.shape().str(), " and b ",
                      b.shape().str(), " do not broadcast to the mask shape ", os.str());
  sa = a.shape(), sb = b.shape();
  take = Tensor::empty(os, a.dtype());
  Tensor out = Tensor::empty(os, a.dtype());
  dispatch_floating(a.dtype(), name, [&](auto zero) {
    using T = decltype(zero);
    T* pt = take.data<T>();
    switch (mask.dtype()) {
      case DType::F32: fill_take<float>(mask, pt); break;
      case DType::F64: fill_take<double>(mask, pt); break;
      case DType::I32: fill_take<int32_t>(mask, pt); break;
      case DType::I64: fill_take<int64_t>(mask, pt); break;
    }
    const Tensor ea = expand_to(a, os), eb = expand_to(b, os);
    const T *pa = ea.data<T>(), *pb = eb.data<T>();
    T* po = out.data<T>();
    parallel_for(out.numel(), kernels::kElementwiseGrain, [&](int64_t i0, int64_t i1) {
      for (int64_t i = i0; i < i1; ++i) po[i] = pt[i] != T(0) ? pa[i] : pb[i];
    });
  });
  return out;
}

std::vector<Tensor> Where::backward(const Tensor& g, Needs n) {
  // The gradient of the branch not taken is exactly zero (a select, not a product,
  // so a non-finite g cannot leak into it).
  auto branch = [&](bool want_a, const Shape& s) {
    Tensor full = Tensor::empty(g.shape(), g.dtype());
    dispatch_floating(g.dtype(), name, [&](auto zero) {
      using T = decltype(zero);
      const T *pg = g.data<T>(), *pt = take.data<T>();
      T* pf = full.data<T>();
      parallel_for(g.numel(), kernels::kElementwiseGrain, [&](int64_t i0, int64_t i1) {
        for (int64_t i = i0; i < i1; ++i) pf[i] = (pt[i] != T(0)) == want_a ? pg[i] : T(0);
      });
    });
    return kernels::sum_to(full, s);
  };
  return {Tensor(), n[1] ? branch(true, sa) : Tensor(), n[2] ? branch(false, sb) : Tensor()};
}

}  // namespace ops

Tensor masked_fill(const Tensor& x, const Tensor& mask, double value) {
  GEOGRAD_CHECK_SHAPE(mask.defined() && mask.shape() == x.shape(), "masked_fill: mask ",
                      mask.defined() ? mask.shape().str() : "undefined", " must have the shape of x ",
                      x.shape().str());
  return where(mask, scalar_like(value, x), x);
}

}  // namespace geograd
