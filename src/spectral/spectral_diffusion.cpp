#include "geograd/spectral/spectral_diffusion.h"

#include <cmath>

#include "geograd/core/error.h"
#include "geograd/core/parallel.h"
#include "geograd/tensor/kernels.h"

namespace geograd::ops {

Tensor SpectralDiffusion::forward(const Tensor& x, const Tensor& time) {
  GEOGRAD_CHECK_SHAPE(x.defined() && x.dim() == 2, "spectral_diffusion: x must be (V, C), got ",
                      x.defined() ? x.shape().str() : "undefined");
  const int64_t V = x.size(0), C = x.size(1);
  GEOGRAD_CHECK_SHAPE(evecs.defined() && evecs.dim() == 2 && evecs.size(0) == V && mass.defined() &&
                          mass.shape() == Shape{V} && evals.defined() && evals.shape() == Shape{evecs.size(1)},
                      "spectral_diffusion: the basis must be evecs (", V, ", K), mass (", V, "), evals (K) for x ",
                      x.shape().str());
  GEOGRAD_CHECK_SHAPE(time.defined() && time.shape() == Shape{C}, "spectral_diffusion: time must be (", C,
                      "), got ", time.defined() ? time.shape().str() : "undefined");
  GEOGRAD_CHECK_SHAPE(evecs.dtype() == x.dtype() && mass.dtype() == x.dtype() && evals.dtype() == x.dtype() &&
                          time.dtype() == x.dtype(),
                      "spectral_diffusion: x, time and the basis must share a dtype");
  const int64_t K = evecs.size(1);
  spectrum = Tensor::empty(Shape{K, C}, x.dtype());
  decay = Tensor::empty(Shape{K, C}, x.dtype());
  Tensor out = Tensor::empty(Shape{V, C}, x.dtype());
  dispatch_floating(x.dtype(), name, [&](auto zero) {
    using T = decltype(zero);
    Tensor weighted = Tensor::empty(Shape{V, C}, x.dtype());
    const T *px = x.data<T>(), *pm = mass.data<T>();
    T* pw = weighted.data<T>();
    parallel_for(V, std::max<int64_t>(1, kernels::kElementwiseGrain / std::max<int64_t>(C, 1)),
                 [&](int64_t r0, int64_t r1) {
                   for (int64_t i = r0; i < r1; ++i)
                     for (int64_t c = 0; c < C; ++c) pw[i * C + c] = pm[i] * px[i * C + c];
                   });
    T* ps = spectrum.data<T>();
    kernels::gemm<T>(true, false, K, C, V, T(1), evecs.data<T>(), K, pw, C, T(0), ps, C);
    const T *pl = evals.data<T>(), *pt = time.data<T>();
    T* pe = decay.data<T>();
    Tensor diffused = Tensor::empty(Shape{K, C}, x.dtype());
    T* pd = diffused.data<T>();
    for (int64_t k = 0; k < K; ++k)
      for (int64_t c = 0; c < C; ++c) {
        pe[k * C + c] = std::exp(-pl[k] * pt[c]);
        pd[k * C + c] = pe[k * C + c] * ps[k * C + c];
      }
    kernels::gemm<T>(false, false, V, C, K, T(1), evecs.data<T>(), K, pd, C, T(0), out.data<T>(), C);
  });
  return out;
}

std::vector<Tensor> SpectralDiffusion::backward(const Tensor& g, Needs n) {
  const int64_t V = evecs.size(0), K = evecs.size(1), C = g.size(1);
  Tensor gx, gt;
  dispatch_floating(g.dtype(), name, [&](auto zero) {
    using T = decltype(zero);
    Tensor gs = Tensor::empty(Shape{K, C}, g.dtype());  // Phi^T g
    T* pgs = gs.data<T>();
    kernels::gemm<T>(true, false, K, C, V, T(1), evecs.data<T>(), K, g.data<T>(), C, T(0), pgs, C);
    const T *pe = decay.data<T>(), *ps = spectrum.data<T>(), *pl = evals.data<T>();
    if (n[1]) {
      gt = Tensor::zeros(Shape{C}, g.dtype());
      T* pt = gt.data<T>();
      for (int64_t k = 0; k < K; ++k)
        for (int64_t c = 0; c < C; ++c) pt[c] -= pl[k] * pe[k * C + c] * ps[k * C + c] * pgs[k * C + c];
    }
    if (n[0]) {
      for (int64_t i = 0; i < K * C; ++i) pgs[i] *= pe[i];
      gx = Tensor::empty(Shape{V, C}, g.dtype());
      T* px = gx.data<T>();
      kernels::gemm<T>(false, false, V, C, K, T(1), evecs.data<T>(), K, pgs, C, T(0), px, C);
      const T* pm = mass.data<T>();
      parallel_for(V, std::max<int64_t>(1, kernels::kElementwiseGrain / std::max<int64_t>(C, 1)),
                   [&](int64_t r0, int64_t r1) {
                     for (int64_t i = r0; i < r1; ++i)
                       for (int64_t c = 0; c < C; ++c) px[i * C + c] *= pm[i];
                   });
    }
  });
  return {gx, gt};
}

}  // namespace geograd::ops
