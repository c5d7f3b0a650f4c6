// 3-NN inverse-distance interpolation (PointNet++ feature propagation).
#include "geograd/points/interpolate.h"

#include <algorithm>

#include "geograd/core/parallel.h"
#include "geograd/ops/index_util.h"

namespace geograd {
namespace ops {

Tensor Interpolate::forward(const Tensor& features, const Tensor& idx, const Tensor& w) {
  GEOGRAD_CHECK_SHAPE(features.defined() && features.dim() == 3, "interpolate: features must be (B, m, C), got ",
                      features.defined() ? features.shape().str() : "undefined");
  GEOGRAD_CHECK_SHAPE(idx.defined() && idx.dim() == 3 && idx.size(0) == features.size(0) && idx.size(2) >= 1,
                      "interpolate: index must be (B, n, K) with B = ", features.size(0), ", got ",
                      idx.defined() ? idx.shape().str() : "undefined");
  GEOGRAD_CHECK_SHAPE(w.defined() && w.shape() == idx.shape() && w.dtype() == features.dtype(), "interpolate: weight ",
                      w.defined() ? w.shape().str() + " " + dtype_name(w.dtype()) : "undefined",
                      " must match index ", idx.shape().str(), " and the dtype of features (",
                      dtype_name(features.dtype()), ")");
  GEOGRAD_CHECK(!(grad_enabled() && w.requires_grad()), "interpolate: the weights take no gradient (in PointNet++ "
                "they come from distances of points that take none); pass weight.detach()");
  const int64_t B = features.size(0), C = features.size(2), n = idx.size(1), K = idx.size(2);
  m = features.size(1);
  detail::check_indices(idx, m, "interpolate (index: rows of features " + features.shape().str() + ")");
  index = idx, weight = w;
  Tensor out = Tensor::empty(Shape{B, n, C}, features.dtype());
  dispatch_floating(features.dtype(), name, [&](auto zero) {
    using T = decltype(zero);
    const T *pf = features.data<T>(), *pw = w.data<T>();
    const int32_t* pi = idx.data<int32_t>();
    T* po = out.data<T>();
    parallel_for(B * n, std::max<int64_t>(1, 4096 / std::max<int64_t>(C * K, 1)), [&](int64_t r0, int64_t r1) {
      for (int64_t r = r0; r < r1; ++r) {
        const T* f = pf + (r / n) * m * C;
        T* o = po + r * C;
        std::fill(o, o + C, T(0));
        for (int64_t k = 0; k < K; ++k) {
          const T wk = pw[r * K + k];
          const T* src = f + pi[r * K + k] * C;
          for (int64_t c = 0; c < C; ++c) o[c] += wk * src[c];
        }
      }
    });
  });
  return out;
}

std::vector<Tensor> Interpolate::backward(const Tensor& g, Needs need) {
  if (!need[0]) return {Tensor(), Tensor(), Tensor()};
  const int64_t B = index.size(0), n = index.size(1), K = index.size(2), C = g.size(2);
  const int32_t* pi = index.data<int32_t>();
  // Target of slot s = (b, i, k): feature row b * m + index[s].
  const auto rev = detail::ReverseIndex::build_keyed(B * n * K, B * m, [&](int64_t s) {
    return (s / (n * K)) * m + pi[s];
  });
  Tensor gf = Tensor::empty(Shape{B, m, C}, g.dtype());
  dispatch_floating(g.dtype(), name, [&](auto zero) {
    using T = decltype(zero);
    const T *pg = g.data<T>(), *pw = weight.data<T>();
    T* po = gf.data<T>();
    parallel_for(B * m, 64, [&](int64_t t0, int64_t t1) {
      for (int64_t t = t0; t < t1; ++t) {
        T* o = po + t * C;
        std::fill(o, o + C, T(0));
        for (int64_t p = rev.offsets[t]; p < rev.offsets[t + 1]; ++p) {
          const int64_t s = rev.positions[p];
          const T ws = pw[s];
          const T* src = pg + (s / K) * C;
          for (int64_t c = 0; c < C; ++c) o[c] += ws * src[c];
        }
      }
    });
  });
  return {gf, Tensor(), Tensor()};
}

}  // namespace ops

namespace points {

KnnResult three_nn(const Tensor& unknown, const Tensor& known) {
  GEOGRAD_CHECK_SHAPE(known.defined() && known.dim() == 3 && known.size(2) == 3 && unknown.defined() &&
                          unknown.dim() == 3 && unknown.size(2) == 3,
                      "three_nn: unknown and known must be (B, n, 3) and (B, m, 3), got ",
                      unknown.defined() ? unknown.shape().str() : "undefined", " and ",
                      known.defined() ? known.shape().str() : "undefined");
  GEOGRAD_CHECK(known.size(1) >= 1, "three_nn: the known cloud is empty: ", known.shape().str());
  return knn_search(unknown, known, static_cast<int>(std::min<int64_t>(3, known.size(1))));
}

Tensor inverse_distance_weights(const Tensor& sqdist) {
  GEOGRAD_CHECK_SHAPE(sqdist.defined() && sqdist.dim() >= 1, "inverse_distance_weights: sqdist must be (..., K)");
  Tensor w = Tensor::empty(sqdist.shape(), sqdist.dtype());
  const int64_t K = sqdist.size(-1), rows = sqdist.numel() / std::max<int64_t>(K, 1);
  dispatch_floating(sqdist.dtype(), "inverse_distance_weights", [&](auto zero) {
    using T = decltype(zero);
    const T* d = sqdist.data<T>();
    T* o = w.data<T>();
    for (int64_t r = 0; r < rows; ++r) {
      T sum = T(0);
      for (int64_t k = 0; k < K; ++k) sum += o[r * K + k] = T(1) / std::max(d[r * K + k], T(1e-10));
      for (int64_t k = 0; k < K; ++k) o[r * K + k] /= sum;
    }
  });
  return w;
}

Tensor three_interpolate(const Tensor& unknown, const Tensor& known, const Tensor& features) {
  const KnnResult nn = three_nn(unknown, known);  // indices and distances carry no graph
  return interpolate(features, nn.index, inverse_distance_weights(nn.sqdist));
}

}  // namespace points
}  // namespace geograd
