#include "geograd/recon/triangle_shape.h"

#include <array>
#include <cmath>

#include "geograd/core/parallel.h"
#include "geograd/ops/index_util.h"

namespace geograd {
namespace ops {
namespace {

template <class T>
using Vec = std::array<T, 3>;

template <class T>
Vec<T> minus(const T* a, const T* b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
template <class T>
T dot(const Vec<T>& a, const Vec<T>& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
template <class T>
Vec<T> cross(const Vec<T>& a, const Vec<T>& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

// cos of the angle between x and y, and (when g != 0) g * d cos / dx, g * d cos / dy
// added to gx, gy.
template <class T>
T cosine(const Vec<T>& x, const Vec<T>& y, T g, Vec<T>* gx, Vec<T>* gy) {
  const T xx = dot(x, x), yy = dot(y, y);
  if (xx == T(0) || yy == T(0)) return T(0);
  const T inv = T(1) / std::sqrt(xx * yy), c = dot(x, y) * inv;
  if (gx) {
    const T gi = g * inv, gcx = g * c / xx, gcy = g * c / yy;
    for (int k = 0; k < 3; ++k) (*gx)[k] += gi * y[k] - gcx * x[k], (*gy)[k] += gi * x[k] - gcy * y[k];
  }
  return c;
}

}  // namespace

Tensor TriangleShape::forward(const Tensor& p, const Tensor& c) {
  GEOGRAD_CHECK_SHAPE(p.defined() && p.dim() == 2 && p.size(1) == 3, "triangle_shape: points must be (n, 3), got ",
                      p.defined() ? p.shape().str() : "undefined");
  GEOGRAD_CHECK_SHAPE(c.defined() && c.dim() == 2 && c.size(1) == 3, "triangle_shape: corners must be (m, 3), got ",
                      c.defined() ? c.shape().str() : "undefined");
  detail::check_indices(c, p.size(0), "triangle_shape (corners: rows of points " + p.shape().str() + ")");
  points = p, corners = c;
  const int64_t m = c.size(0);
  Tensor out = Tensor::empty(Shape{m, 4}, p.dtype());
  dispatch_floating(p.dtype(), name, [&](auto zero) {
    using T = decltype(zero);
    const T* pp = p.data<T>();
    const int32_t* pc = c.data<int32_t>();
    T* po = out.data<T>();
    parallel_for(m, 2048, [&](int64_t t0, int64_t t1) {
      for (int64_t t = t0; t < t1; ++t) {
        const T *a = pp + 3 * pc[3 * t], *b = pp + 3 * pc[3 * t + 1], *cc = pp + 3 * pc[3 * t + 2];
        const Vec<T> ab = minus(b, a), ac = minus(cc, a), bc = minus(cc, b);
        const Vec<T> ba = minus(a, b), ca = minus(a, cc), cb = minus(b, cc);
        const Vec<T> n = cross(ab, ac);
        T* o = po + 4 * t;
        o[0] = std::sqrt(dot(n, n));
        o[1] = cosine<T>(ab, ac, T(0), nullptr, nullptr);
        o[2] = cosine<T>(ba, bc, T(0), nullptr, nullptr);
        o[3] = cosine<T>(ca, cb, T(0), nullptr, nullptr);
      }
    });
  });
  return out;
}

std::vector<Tensor> TriangleShape::backward(const Tensor& g, Needs need) {
  if (!need[0]) return {Tensor(), Tensor()};
  const int64_t m = corners.size(0);
  Tensor gp = Tensor::zeros(points.shape(), g.dtype());
  dispatch_floating(g.dtype(), name, [&](auto zero) {
    using T = decltype(zero);
    const T *pp = points.data<T>(), *pg = g.data<T>();
    const int32_t* pc = corners.data<int32_t>();
    T* go = gp.data<T>();
    for (int64_t t = 0; t < m; ++t) {  // serial: triangles share corners
      const int32_t ia = pc[3 * t], ib = pc[3 * t + 1], ic = pc[3 * t + 2];
      const T *a = pp + 3 * ia, *b = pp + 3 * ib, *c = pp + 3 * ic;
      const T* gt = pg + 4 * t;
      const Vec<T> ab = minus(b, a), ac = minus(c, a), bc = minus(c, b);
      Vec<T> gab{}, gac{}, gbc{}, gba{}, gca{}, gcb{};
      const Vec<T> n = cross(ab, ac);
      const T area = std::sqrt(dot(n, n));
      if (area > T(0)) {
        // d|n| = n/|n| . (dab x ac + ab x dac) = dab . (ac x u) + dac . (u x ab)
        const Vec<T> u{n[0] / area, n[1] / area, n[2] / area};
        const Vec<T> via_ab = cross(ac, u), via_ac = cross(u, ab);
        for (int k = 0; k < 3; ++k) gab[k] += gt[0] * via_ab[k], gac[k] += gt[0] * via_ac[k];
      }
      const Vec<T> ba = minus(a, b), ca = minus(a, c), cb = minus(b, c);
      cosine<T>(ab, ac, gt[1], &gab, &gac);
      cosine<T>(ba, bc, gt[2], &gba, &gbc);
      cosine<T>(ca, cb, gt[3], &gca, &gcb);
      T *ga = go + 3 * ia, *gb = go + 3 * ib, *gc = go + 3 * ic;
      for (int k = 0; k < 3; ++k) {
        // ab = b - a, ac = c - a, bc = c - b, ba = a - b, ca = a - c, cb = b - c
        ga[k] += -gab[k] - gac[k] + gba[k] + gca[k];
        gb[k] += gab[k] - gbc[k] - gba[k] + gcb[k];
        gc[k] += gac[k] + gbc[k] - gca[k] - gcb[k];
      }
    }
  });
  return {gp, Tensor()};
}

}  // namespace ops
}  // namespace geograd
