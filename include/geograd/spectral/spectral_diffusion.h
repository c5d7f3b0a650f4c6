#pragma once
// DiffusionNet's learned diffusion in the spectral domain: each channel c of the
// per-vertex features x diffuses for its own time t_c,
//   x' = Phi (exp(-lambda t^T) .* (Phi^T (M x)))
// with Phi the M-orthonormal eigenvectors (V x K), lambda their eigenvalues and M
// the lumped mass. The mass in the projection matters: Phi^T x alone is not the
// basis coefficients. At t = 0 this is the projection onto the K modes, not x.
// Differentiable in x and t:
//   dL/dx = M Phi (E .* Phi^T g),   dL/dt_c = -sum_k lambda_k E_kc s_kc (Phi^T g)_kc
// with E = exp(-lambda t^T) and s = Phi^T (M x). Keeping t >= 1e-8 is the
// caller's projection step (models/diffusionnet), as in the reference.
#include "geograd/spectral/op_registry.h"

namespace geograd {
namespace ops {

// x: (V, C), time: (C); evecs (V, K), mass (V), evals (K) of x's dtype -> (V, C).
struct SpectralDiffusion {
  static constexpr const char* name = "spectral_diffusion";
  Tensor evecs, mass, evals;
  Tensor spectrum, decay;  // saved: s = Phi^T M x and E, both (K, C)
  Tensor forward(const Tensor& x, const Tensor& time);
  std::vector<Tensor> backward(const Tensor& g, Needs n);
};

}  // namespace ops

namespace spectral {

// The eigenbasis and mass of one mesh as tensors of the features' dtype.
struct SpectralBasis {
  Tensor mass, evals, evecs;  // (V), (K), (V, K)
};

inline Tensor spectral_diffusion(const Tensor& x, const Tensor& time, const SpectralBasis& basis) {
  ops::SpectralDiffusion op;
  op.evecs = basis.evecs, op.mass = basis.mass, op.evals = basis.evals;
  return record(op, x, time);
}

}  // namespace spectral
}  // namespace geograd
