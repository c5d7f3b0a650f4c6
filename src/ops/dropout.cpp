#include "geograd/ops/dropout.h"

#include "geograd/core/random.h"
#include "geograd/tensor/kernels.h"

namespace geograd {
namespace ops {

namespace {
// out[i] = a[i] * b[i] (same shape and dtype).
Tensor times(const Tensor& a, const Tensor& b) {
  Tensor out = Tensor::empty(a.shape(), a.dtype());
  dispatch_floating(a.dtype(), "dropout", [&](auto zero) {
    using T = decltype(zero);
    const T *pa = a.data<T>(), *pb = b.data<T>();
    T* po = out.data<T>();
    parallel_for(a.numel(), kernels::kElementwiseGrain, [&](int64_t i0, int64_t i1) {
      for (int64_t i = i0; i < i1; ++i) po[i] = pa[i] * pb[i];
    });
  });
  return out;
}
}  // namespace

Tensor Dropout::forward(const Tensor& x) {
  GEOGRAD_CHECK_SHAPE(p >= 0 && p <= 1, "dropout: probability must be in [0, 1], got ", p);
  mask = Tensor::empty(x.shape(), x.dtype());
  dispatch_floating(x.dtype(), name, [&](auto zero) {
    using T = decltype(zero);
    const T scale = p < 1 ? T(1 / (1 - p)) : T(0);  // p == 1 drops everything
    T* pm = mask.data<T>();
    parallel_for(x.numel(), kernels::kElementwiseGrain, [&](int64_t i0, int64_t i1) {
      for (int64_t i = i0; i < i1; ++i) {
        const double u = static_cast<double>(hash_draw(seed, static_cast<uint64_t>(i)) >> 11) * 0x1.0p-53;
        pm[i] = u >= p ? scale : T(0);
      }
    });
  });
  return times(x, mask);
}

std::vector<Tensor> Dropout::backward(const Tensor& g, Needs) { return {times(g, mask)}; }

}  // namespace ops

Tensor dropout(const Tensor& x, double p, bool training) {
  GEOGRAD_CHECK_SHAPE(x.defined(), "dropout: input is undefined");
  GEOGRAD_CHECK_SHAPE(p >= 0 && p <= 1, "dropout: probability must be in [0, 1], got ", p);
  if (!training || p == 0) return x;
  ops::Dropout op;
  op.p = p;
  op.seed = global_rng().next();
  return record(op, x);
}

}  // namespace geograd
