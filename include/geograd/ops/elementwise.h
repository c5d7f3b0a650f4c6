#pragma once
// Element-wise ops. Binary ops broadcast NumPy-style; their backward sums the
// gradient back down to each input's shape.
#include <cmath>

#include "geograd/ops/record.h"
#include "geograd/tensor/kernels.h"

namespace geograd {
namespace ops {

inline void check_same_dtype(const Tensor& a, const Tensor& b, const char* op) {
  GEOGRAD_CHECK_SHAPE(a.dtype() == b.dtype(), op, ": dtypes differ (", dtype_name(a.dtype()), " and ",
                      dtype_name(b.dtype()), ")");
}

// out = f(a, b) in the broadcast shape.
template <class F>
Tensor broadcast_apply(const Tensor& a, const Tensor& b, const char* op, const F& f) {
  check_same_dtype(a, b, op);
  Tensor out = Tensor::empty(broadcast_shapes(a.shape(), b.shape(), op), a.dtype());
  dispatch_floating(a.dtype(), op, [&](auto zero) {
    using T = decltype(zero);
    kernels::broadcast_binary<T>(a, b, out, [&f](T x, T y) { return f(x, y); });
  });
  return out;
}

// a, b: any shapes that broadcast together.
struct Add {
  static constexpr const char* name = "add";
  Shape sa, sb;
  Tensor forward(const Tensor& a, const Tensor& b) {
    sa = a.shape(), sb = b.shape();
    return broadcast_apply(a, b, name, [](auto x, auto y) { return x + y; });
  }
  std::vector<Tensor> backward(const Tensor& g, Needs n) {
    return {n[0] ? kernels::sum_to(g, sa) : Tensor(), n[1] ? kernels::sum_to(g, sb) : Tensor()};
  }
};

struct Sub {
  static constexpr const char* name = "sub";
  Shape sa, sb;
  Tensor forward(const Tensor& a, const Tensor& b) {
    sa = a.shape(), sb = b.shape();
    return broadcast_apply(a, b, name, [](auto x, auto y) { return x - y; });
  }
  std::vector<Tensor> backward(const Tensor& g, Needs n);
};

struct Mul {
  static constexpr const char* name = "mul";
  Tensor a, b;
  Tensor forward(const Tensor& x, const Tensor& y) {
    a = x, b = y;
    return broadcast_apply(a, b, name, [](auto p, auto q) { return p * q; });
  }
  std::vector<Tensor> backward(const Tensor& g, Needs n) {
    auto mul = [](auto p, auto q) { return p * q; };
    return {n[0] ? kernels::sum_to(broadcast_apply(g, b, name, mul), a.shape()) : Tensor(),
            n[1] ? kernels::sum_to(broadcast_apply(g, a, name, mul), b.shape()) : Tensor()};
  }
};

struct Div {
  static constexpr const char* name = "div";
  Tensor a, b;
  Tensor forward(const Tensor& x, const Tensor& y) {
    a = x, b = y;
    return broadcast_apply(a, b, name, [](auto p, auto q) { return p / q; });
  }
  std::vector<Tensor> backward(const Tensor& g, Needs n);
};

// Unary ops share one forward/backward; each defines f(x) and df(x, y) with y = f(x).
template <class D>
struct Unary {
  Tensor x, y;
  Tensor forward(const Tensor& in) {
    x = in;
    Tensor out = Tensor::empty(in.shape(), in.dtype());
    const D& self = static_cast<const D&>(*this);
    dispatch_floating(in.dtype(), D::name, [&](auto zero) {
      using T = decltype(zero);
      kernels::map<T>(in.data<T>(), out.data<T>(), in.numel(), [&self](T v) { return self.f(v); });
    });
    y = out.detach();
    return out;
  }
  std::vector<Tensor> backward(const Tensor& g, Needs) {
    Tensor gx = Tensor::empty(x.shape(), x.dtype());
    const D& self = static_cast<const D&>(*this);
    dispatch_floating(x.dtype(), D::name, [&](auto zero) {
      using T = decltype(zero);
      const T *px = x.data<T>(), *py = y.data<T>(), *pg = g.data<T>();
      T* po = gx.data<T>();
      parallel_for(x.numel(), kernels::kElementwiseGrain, [&](int64_t b, int64_t e) {
        for (int64_t i = b; i < e; ++i) {
          const T d = self.df(px[i], py[i]);  // as a local, GCC 12 vectorizes the loop (relu's branch goes)
          po[i] = pg[i] * d;
        }
      });
    });
    return {gx};
  }
};

struct Neg : Unary<Neg> {
  static constexpr const char* name = "neg";
  template <class T> T f(T v) const { return -v; }
  template <class T> T df(T, T) const { return T(-1); }
};
struct Exp : Unary<Exp> {
  static constexpr const char* name = "exp";
  template <class T> T f(T v) const { return std::exp(v); }
  template <class T> T df(T, T y) const { return y; }
};
struct Log : Unary<Log> {
  static constexpr const char* name = "log";
  template <class T> T f(T v) const { return std::log(v); }
  template <class T> T df(T v, T) const { return T(1) / v; }
};
struct Sqrt : Unary<Sqrt> {
  static constexpr const char* name = "sqrt";
  template <class T> T f(T v) const { return std::sqrt(v); }
  template <class T> T df(T, T y) const { return T(0.5) / y; }
};
// d|x|/dx at 0 is taken as 0, as PyTorch does.
struct Abs : Unary<Abs> {
  static constexpr const char* name = "abs";
  template <class T> T f(T v) const { return std::abs(v); }
  template <class T> T df(T v, T) const { return T((v > 0) - (v < 0)); }
};
struct PowScalar : Unary<PowScalar> {
  static constexpr const char* name = "pow";
  double p = 1;
  template <class T> T f(T v) const { return p == 2 ? v * v : std::pow(v, T(p)); }
  template <class T> T df(T v, T) const { return p == 2 ? T(2) * v : T(p) * std::pow(v, T(p - 1)); }
};
// Gradient 1 inside [lo, hi] (boundaries included, as PyTorch), 0 outside.
struct Clamp : Unary<Clamp> {
  static constexpr const char* name = "clamp";
  double lo = -INFINITY, hi = INFINITY;
  template <class T> T f(T v) const { return v < T(lo) ? T(lo) : (v > T(hi) ? T(hi) : v); }
  template <class T> T df(T v, T) const { return T(v >= T(lo) && v <= T(hi)); }
};
// relu'(0) = 0, as PyTorch.
struct Relu : Unary<Relu> {
  static constexpr const char* name = "relu";
  template <class T> T f(T v) const { return v > 0 ? v : T(0); }
  template <class T> T df(T v, T) const { return T(v > 0); }
};
struct LeakyRelu : Unary<LeakyRelu> {
  static constexpr const char* name = "leaky_relu";
  double slope = 0.01;
  template <class T> T f(T v) const { return v > 0 ? v : T(slope) * v; }
  template <class T> T df(T v, T) const { return v > 0 ? T(1) : T(slope); }
};
struct Elu : Unary<Elu> {
  static constexpr const char* name = "elu";
  double alpha = 1.0;
  template <class T> T f(T v) const { return v > 0 ? v : T(alpha) * std::expm1(v); }
  template <class T> T df(T v, T y) const { return v > 0 ? T(1) : y + T(alpha); }
};
// Exact GELU: x * Phi(x).
struct Gelu : Unary<Gelu> {
  static constexpr const char* name = "gelu";
  template <class T> T f(T v) const { return T(0.5) * v * (T(1) + std::erf(v * T(M_SQRT1_2))); }
  template <class T> T df(T v, T) const {
    const T cdf = T(0.5) * (T(1) + std::erf(v * T(M_SQRT1_2)));
    return cdf + v * std::exp(T(-0.5) * v * v) * T(0.3989422804014327);
  }
};
struct Sigmoid : Unary<Sigmoid> {
  static constexpr const char* name = "sigmoid";
  template <class T> T f(T v) const { return v >= 0 ? T(1) / (T(1) + std::exp(-v)) : std::exp(v) / (T(1) + std::exp(v)); }
  template <class T> T df(T, T y) const { return y * (T(1) - y); }
};
struct Tanh : Unary<Tanh> {
  static constexpr const char* name = "tanh";
  template <class T> T f(T v) const { return std::tanh(v); }
  template <class T> T df(T, T y) const { return T(1) - y * y; }
};
// log(1 + e^x), computed without overflow.
struct Softplus : Unary<Softplus> {
  static constexpr const char* name = "softplus";
  template <class T> T f(T v) const { return v > 0 ? v + std::log1p(std::exp(-v)) : std::log1p(std::exp(v)); }
  template <class T> T df(T v, T) const { return v >= 0 ? T(1) / (T(1) + std::exp(-v)) : std::exp(v) / (T(1) + std::exp(v)); }
};

inline std::vector<Tensor> Sub::backward(const Tensor& g, Needs n) {
  return {n[0] ? kernels::sum_to(g, sa) : Tensor(), n[1] ? kernels::sum_to(record(Neg{}, g), sb) : Tensor()};
}

inline std::vector<Tensor> Div::backward(const Tensor& g, Needs n) {
  // d(a/b)/da = 1/b, d(a/b)/db = -a/b^2
  Tensor ga, gb;
  if (n[0]) ga = kernels::sum_to(broadcast_apply(g, b, name, [](auto p, auto q) { return p / q; }), a.shape());
  if (n[1]) {
    Tensor q = broadcast_apply(a, b, name, [](auto p, auto r) { return -p / (r * r); });
    gb = kernels::sum_to(broadcast_apply(g, q, name, [](auto p, auto r) { return p * r; }), b.shape());
  }
  return {ga, gb};
}

}  // namespace ops

// --- functions and operators ---
inline Tensor scalar_like(double v, const Tensor& t) { return Tensor::scalar(v, t.dtype()); }

inline Tensor add(const Tensor& a, const Tensor& b) { return record(ops::Add{}, a, b); }
inline Tensor sub(const Tensor& a, const Tensor& b) { return record(ops::Sub{}, a, b); }
inline Tensor mul(const Tensor& a, const Tensor& b) { return record(ops::Mul{}, a, b); }
inline Tensor div(const Tensor& a, const Tensor& b) { return record(ops::Div{}, a, b); }
inline Tensor operator+(const Tensor& a, const Tensor& b) { return add(a, b); }
inline Tensor operator-(const Tensor& a, const Tensor& b) { return sub(a, b); }
inline Tensor operator*(const Tensor& a, const Tensor& b) { return mul(a, b); }
inline Tensor operator/(const Tensor& a, const Tensor& b) { return div(a, b); }
inline Tensor operator+(const Tensor& a, double s) { return add(a, scalar_like(s, a)); }
inline Tensor operator-(const Tensor& a, double s) { return sub(a, scalar_like(s, a)); }
inline Tensor operator*(const Tensor& a, double s) { return mul(a, scalar_like(s, a)); }
inline Tensor operator/(const Tensor& a, double s) { return mul(a, scalar_like(1.0 / s, a)); }
inline Tensor operator+(double s, const Tensor& a) { return a + s; }
inline Tensor operator*(double s, const Tensor& a) { return a * s; }
inline Tensor operator-(double s, const Tensor& a) { return sub(scalar_like(s, a), a); }
inline Tensor operator/(double s, const Tensor& a) { return div(scalar_like(s, a), a); }

inline Tensor neg(const Tensor& x) { return record(ops::Neg{}, x); }
inline Tensor operator-(const Tensor& x) { return neg(x); }
inline Tensor exp(const Tensor& x) { return record(ops::Exp{}, x); }
inline Tensor log(const Tensor& x) { return record(ops::Log{}, x); }
inline Tensor sqrt(const Tensor& x) { return record(ops::Sqrt{}, x); }
inline Tensor abs(const Tensor& x) { return record(ops::Abs{}, x); }
inline Tensor pow(const Tensor& x, double p) { ops::PowScalar op; op.p = p; return record(op, x); }
inline Tensor square(const Tensor& x) { return pow(x, 2.0); }
inline Tensor clamp(const Tensor& x, double lo, double hi) { ops::Clamp op; op.lo = lo; op.hi = hi; return record(op, x); }
inline Tensor clamp_min(const Tensor& x, double lo) { return clamp(x, lo, INFINITY); }
inline Tensor clamp_max(const Tensor& x, double hi) { return clamp(x, -INFINITY, hi); }
inline Tensor relu(const Tensor& x) { return record(ops::Relu{}, x); }
inline Tensor leaky_relu(const Tensor& x, double slope = 0.01) { ops::LeakyRelu op; op.slope = slope; return record(op, x); }
inline Tensor elu(const Tensor& x, double alpha = 1.0) { ops::Elu op; op.alpha = alpha; return record(op, x); }
inline Tensor gelu(const Tensor& x) { return record(ops::Gelu{}, x); }
inline Tensor sigmoid(const Tensor& x) { return record(ops::Sigmoid{}, x); }
inline Tensor tanh(const Tensor& x) { return record(ops::Tanh{}, x); }
inline Tensor softplus(const Tensor& x) { return record(ops::Softplus{}, x); }

}  // namespace geograd
