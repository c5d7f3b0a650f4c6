// Barycentric lifting of UV points (recon/lift.h).
#include "geograd/recon/lift.h"

#include <algorithm>

#include "geograd/core/parallel.h"
#include "geograd/ops/index_util.h"

namespace geograd {
namespace ops {
namespace {

// The barycentric coordinates of (x, y) in triangle t of uv_vertices and their
// gradients: b[k] = b0[k] + db[k] . (x, y) - the map is affine.
template <class T>
struct Barycentric {
  T b[3], db[3][2];
  Barycentric(const T* uvv, const int32_t* tri, T x, T y) {
    const T ax = uvv[2 * tri[0]], ay = uvv[2 * tri[0] + 1];
    const T e1x = uvv[2 * tri[1]] - ax, e1y = uvv[2 * tri[1] + 1] - ay;
    const T e2x = uvv[2 * tri[2]] - ax, e2y = uvv[2 * tri[2] + 1] - ay;
    const T inv = T(1) / (e1x * e2y - e1y * e2x);
    const T qx = x - ax, qy = y - ay;
    b[1] = (qx * e2y - qy * e2x) * inv;
    b[2] = (e1x * qy - e1y * qx) * inv;
    b[0] = T(1) - b[1] - b[2];
    db[1][0] = e2y * inv, db[1][1] = -e2x * inv;
    db[2][0] = -e1y * inv, db[2][1] = e1x * inv;
    db[0][0] = -db[1][0] - db[2][0], db[0][1] = -db[1][1] - db[2][1];
  }
};

}  // namespace

Tensor Lift::forward(const Tensor& p, const Tensor& d, const Tensor& uvv, const Tensor& tri, const Tensor& f) {
  auto str = [](const Tensor& t) { return t.defined() ? t.shape().str() + " " + dtype_name(t.dtype()) : "undefined"; };
  GEOGRAD_CHECK_SHAPE(p.defined() && p.dim() == 2 && p.size(1) == 2, "lift: uv must be (n, 2), got ", str(p));
  GEOGRAD_CHECK_SHAPE(d.defined() && d.dim() == 2 && d.dtype() == p.dtype(), "lift: data must be (V, C) of uv's dtype (",
                      dtype_name(p.dtype()), "), got ", str(d));
  GEOGRAD_CHECK_SHAPE(uvv.defined() && uvv.dim() == 2 && uvv.size(1) == 2 && uvv.size(0) == d.size(0) &&
                          uvv.dtype() == p.dtype(),
                      "lift: uv_vertices must be (V, 2) with V = ", d.size(0), " (data's rows) of uv's dtype, got ",
                      str(uvv));
  GEOGRAD_CHECK_SHAPE(tri.defined() && tri.dim() == 2 && tri.size(1) == 3 && tri.dtype() == DType::I32,
                      "lift: triangles must be (F, 3) int32, got ", str(tri));
  GEOGRAD_CHECK_SHAPE(f.defined() && f.dim() == 1 && f.size(0) == p.size(0) && f.dtype() == DType::I32,
                      "lift: face must be (n) int32 with n = ", p.size(0), ", got ", str(f));
  GEOGRAD_CHECK(!(grad_enabled() && uvv.requires_grad()),
                "lift: the chart's UV mesh takes no gradient; pass uv_vertices.detach()");
  detail::check_indices(tri, d.size(0), "lift (triangles: rows of data " + d.shape().str() + ")");
  detail::check_indices(f, tri.size(0), "lift (face: rows of triangles " + tri.shape().str() + ")");
  const int64_t n = p.size(0), C = d.size(1);
  dispatch_floating(p.dtype(), name, [&](auto zero) {
    using T = decltype(zero);
    const T* v = uvv.data<T>();
    const int32_t* t = tri.data<int32_t>();
    for (int64_t k = 0; k < tri.size(0); ++k) {
      const T area = (v[2 * t[3 * k + 1]] - v[2 * t[3 * k]]) * (v[2 * t[3 * k + 2] + 1] - v[2 * t[3 * k] + 1]) -
                     (v[2 * t[3 * k + 1] + 1] - v[2 * t[3 * k] + 1]) * (v[2 * t[3 * k + 2]] - v[2 * t[3 * k]]);
      GEOGRAD_CHECK(area != T(0), "lift: UV triangle ", k, " has zero area");
    }
  });
  uv = p.detach(), data = d.detach(), uv_vertices = uvv, triangles = tri, face = f;
  Tensor out = Tensor::empty(Shape{n, C}, p.dtype());
  dispatch_floating(p.dtype(), name, [&](auto zero) {
    using T = decltype(zero);
    const T *pu = p.data<T>(), *pd = d.data<T>(), *pv = uvv.data<T>();
    const int32_t *pt = tri.data<int32_t>(), *pf = f.data<int32_t>();
    T* po = out.data<T>();
    parallel_for(n, std::max<int64_t>(1, 4096 / std::max<int64_t>(3 * C, 1)), [&](int64_t i0, int64_t i1) {
      for (int64_t i = i0; i < i1; ++i) {
        const int32_t* c = pt + 3 * pf[i];
        const Barycentric<T> b(pv, c, pu[2 * i], pu[2 * i + 1]);
        T* o = po + i * C;
        for (int64_t ch = 0; ch < C; ++ch)
          o[ch] = b.b[0] * pd[c[0] * C + ch] + b.b[1] * pd[c[1] * C + ch] + b.b[2] * pd[c[2] * C + ch];
      }
    });
  });
  return out;
}

std::vector<Tensor> Lift::backward(const Tensor& g, Needs need) {
  const int64_t n = uv.size(0), C = data.size(1), V = data.size(0);
  const int32_t *pt = triangles.data<int32_t>(), *pf = face.data<int32_t>();
  Tensor guv, gdata;
  dispatch_floating(g.dtype(), name, [&](auto zero) {
    using T = decltype(zero);
    const T *pg = g.data<T>(), *pu = uv.data<T>(), *pd = data.data<T>(), *pv = uv_vertices.data<T>();
    if (need[0]) {
      guv = Tensor::empty(Shape{n, 2}, g.dtype());
      T* o = guv.data<T>();
      parallel_for(n, 256, [&](int64_t i0, int64_t i1) {
        for (int64_t i = i0; i < i1; ++i) {
          const int32_t* c = pt + 3 * pf[i];
          const Barycentric<T> b(pv, c, pu[2 * i], pu[2 * i + 1]);
          T gx = 0, gy = 0;
          for (int k = 0; k < 3; ++k) {
            T dot = 0;  // g[i] . data[corner k]
            for (int64_t ch = 0; ch < C; ++ch) dot += pg[i * C + ch] * pd[c[k] * C + ch];
            gx += dot * b.db[k][0], gy += dot * b.db[k][1];
          }
          o[2 * i] = gx, o[2 * i + 1] = gy;
        }
      });
    }
    if (need[1]) {
      // Corner slot s = (i, k) feeds data row triangles[face[i], k].
      const auto rev = detail::ReverseIndex::build_keyed(3 * n, V, [&](int64_t s) { return pt[3 * pf[s / 3] + s % 3]; });
      gdata = Tensor::empty(Shape{V, C}, g.dtype());
      T* o = gdata.data<T>();
      parallel_for(V, 64, [&](int64_t v0, int64_t v1) {
        for (int64_t v = v0; v < v1; ++v) {
          T* row = o + v * C;
          std::fill(row, row + C, T(0));
          for (int64_t q = rev.offsets[v]; q < rev.offsets[v + 1]; ++q) {
            const int64_t s = rev.positions[q], i = s / 3;
            const Barycentric<T> b(pv, pt + 3 * pf[i], pu[2 * i], pu[2 * i + 1]);
            const T w = b.b[s % 3];
            for (int64_t ch = 0; ch < C; ++ch) row[ch] += w * pg[i * C + ch];
          }
        }
      });
    }
  });
  return {guv, gdata, Tensor(), Tensor(), Tensor()};
}

}  // namespace ops
}  // namespace geograd
