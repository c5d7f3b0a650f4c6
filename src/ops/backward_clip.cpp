#include "geograd/ops/backward_clip.h"

#include <cmath>

#include "geograd/core/error.h"

namespace geograd {
namespace ops {

Tensor ClipBackwardNorm::forward(const Tensor& x) {
  GEOGRAD_CHECK_SHAPE(x.defined(), "clip_backward_norm: undefined input");
  dispatch_floating(x.dtype(), name, [](auto) {});
  return x.detach();
}

std::vector<Tensor> ClipBackwardNorm::backward(const Tensor& g, Needs n) {
  if (!n[0]) return {Tensor()};
  Tensor out = Tensor::empty(g.shape(), g.dtype());
  dispatch_floating(g.dtype(), name, [&](auto zero) {
    using T = decltype(zero);
    const T* pg = g.data<T>();
    T* po = out.data<T>();
    double sum = 0;
    for (int64_t i = 0; i < g.numel(); ++i) sum += static_cast<double>(pg[i]) * static_cast<double>(pg[i]);
    const double norm = std::sqrt(sum);
    const T scale = norm > max_norm ? static_cast<T>(max_norm / norm) : T(1);
    for (int64_t i = 0; i < g.numel(); ++i) po[i] = pg[i] * scale;
  });
  return {out};
}

}  // namespace ops

Tensor clip_backward_norm(const Tensor& x, double max_norm) {
  GEOGRAD_CHECK(max_norm > 0, "clip_backward_norm: max_norm must be positive, got ", max_norm);
  ops::ClipBackwardNorm op;
  op.max_norm = max_norm;
  return record(std::move(op), x);
}

}  // namespace geograd
