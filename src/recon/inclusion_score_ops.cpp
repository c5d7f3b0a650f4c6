// The three stages of the soft regular triangulation as ops (see
// recon/inclusion_score.h): power bisectors, power vertices, reduced-cell distance.
// Every loop runs over the centre points i, each of which owns its rows of every
// tensor, so the parallel loops write disjoint memory; only the bisectors' backward
// scatters into other points (serially, in a fixed order).
#include <cmath>

#include "geograd/core/parallel.h"
#include "geograd/ops/index_util.h"
#include "geograd/recon/inclusion_score.h"

namespace geograd {
namespace ops {
namespace {

constexpr double kFarAway = 1e7;         // a power vertex of parallel bisectors
constexpr double kOutside = -1e6;        // the distance of such a vertex: never a triangle
constexpr double kNoConstraint = 1e10;   // distance with no third half-plane / offset of a void one
constexpr double kParallelSine = 1e-6;   // the authors' EPS on the homogeneous third coordinate

void check_points(const Tensor& points, const Tensor& weights) {
  GEOGRAD_CHECK_SHAPE(points.defined() && points.dim() == 2 && points.size(1) == 2,
                      "power_bisectors: points must be (n, 2), got ",
                      points.defined() ? points.shape().str() : "undefined");
  GEOGRAD_CHECK_SHAPE(weights.defined() && weights.dim() == 1 && weights.size(0) == points.size(0) &&
                          weights.dtype() == points.dtype(),
                      "power_bisectors: weights must be (", points.size(0), ") of the points' dtype, got ",
                      weights.defined() ? weights.shape().str() + " " + dtype_name(weights.dtype()) : "undefined");
}

void check_pairs(const Tensor& pairs, int64_t n, int64_t K, const char* op) {
  GEOGRAD_CHECK_SHAPE(pairs.defined() && pairs.dim() == 3 && pairs.size(0) == n && pairs.size(2) == 2,
                      op, ": pairs must be (", n, ", T, 2), got ", pairs.defined() ? pairs.shape().str() : "undefined");
  detail::check_indices(pairs, K, std::string(op) + " (pairs: indices into " + std::to_string(K) + " neighbours)",
                        true);
}

void check_half_planes(const Tensor& h, const char* op) {
  GEOGRAD_CHECK_SHAPE(h.defined() && h.dim() == 3 && h.size(2) == 3, op, ": half-planes must be (n, K, 3), got ",
                      h.defined() ? h.shape().str() : "undefined");
}

}  // namespace

Tensor PowerBisectors::forward(const Tensor& p, const Tensor& w, const Tensor& nb) {
  check_points(p, w);
  const int64_t n = p.size(0);
  GEOGRAD_CHECK_SHAPE(nb.defined() && nb.dim() == 2 && nb.size(0) == n, "power_bisectors: neighbours must be (", n,
                      ", K), got ", nb.defined() ? nb.shape().str() : "undefined");
  detail::check_indices(nb, n, "power_bisectors (neighbours: rows of points " + p.shape().str() + ")");
  points = p, weights = w, neighbours = nb;
  const int64_t K = nb.size(1);
  Tensor out = Tensor::empty(Shape{n, K, 3}, p.dtype());
  dispatch_floating(p.dtype(), name, [&](auto zero) {
    using T = decltype(zero);
    const T *pp = p.data<T>(), *pw = w.data<T>();
    const int32_t* pn = nb.data<int32_t>();
    T* po = out.data<T>();
    parallel_for(n * K, 1024, [&](int64_t s0, int64_t s1) {
      for (int64_t s = s0; s < s1; ++s) {
        const int64_t i = s / K, j = pn[s];
        const T dx = pp[2 * j] - pp[2 * i], dy = pp[2 * j + 1] - pp[2 * i + 1];
        const T r = std::sqrt(dx * dx + dy * dy);
        T* o = po + 3 * s;
        if (r == T(0)) {
          o[0] = o[1] = T(0), o[2] = T(-kNoConstraint);
          continue;
        }
        // The bisector's distance from p_i along n: r/2 + (w_i - w_j) / (2r).
        o[0] = dx / r, o[1] = dy / r, o[2] = -(r / 2 + (pw[i] - pw[j]) / (2 * r));
      }
    });
  });
  return out;
}

std::vector<Tensor> PowerBisectors::backward(const Tensor& g, Needs need) {
  const int64_t n = points.size(0), K = neighbours.size(1);
  Tensor gp = Tensor::zeros(points.shape(), g.dtype()), gw = Tensor::zeros(weights.shape(), g.dtype());
  dispatch_floating(g.dtype(), name, [&](auto zero) {
    using T = decltype(zero);
    const T *pp = points.data<T>(), *pw = weights.data<T>(), *pg = g.data<T>();
    const int32_t* pn = neighbours.data<int32_t>();
    T *gpp = gp.data<T>(), *gpw = gw.data<T>();
    for (int64_t s = 0; s < n * K; ++s) {
      const int64_t i = s / K, j = pn[s];
      const T dx = pp[2 * j] - pp[2 * i], dy = pp[2 * j + 1] - pp[2 * i + 1];
      const T r = std::sqrt(dx * dx + dy * dy);
      if (r == T(0)) continue;
      const T nx = dx / r, ny = dy / r, gnx = pg[3 * s], gny = pg[3 * s + 1], gc = pg[3 * s + 2];
      // n = d / r: dn/dd = (I - n n^T) / r; c = -(r/2 + dw/(2r)): dc/dd = -(1/2 - dw/(2 r^2)) n.
      const T dw = pw[i] - pw[j];
      const T along = nx * gnx + ny * gny;
      const T dc = -(T(0.5) - dw / (2 * r * r)) * gc;
      const T gdx = (gnx - nx * along) / r + dc * nx, gdy = (gny - ny * along) / r + dc * ny;
      gpp[2 * i] -= gdx, gpp[2 * i + 1] -= gdy;
      gpp[2 * j] += gdx, gpp[2 * j + 1] += gdy;
      gpw[i] -= gc / (2 * r);
      gpw[j] += gc / (2 * r);
    }
  });
  return {need[0] ? gp : Tensor(), need[1] ? gw : Tensor(), Tensor()};
}

Tensor PowerVertices::forward(const Tensor& h, const Tensor& pr) {
  check_half_planes(h, name);
  const int64_t n = h.size(0), K = h.size(1);
  check_pairs(pr, n, K, name);
  half_planes = h, pairs = pr;
  const int64_t T_ = pr.size(1);
  Tensor out = Tensor::empty(Shape{n, T_, 2}, h.dtype());
  dispatch_floating(h.dtype(), name, [&](auto zero) {
    using T = decltype(zero);
    const T* ph = h.data<T>();
    const int32_t* pq = pr.data<int32_t>();
    T* po = out.data<T>();
    parallel_for(n * T_, 4096, [&](int64_t s0, int64_t s1) {
      for (int64_t s = s0; s < s1; ++s) {
        const int64_t i = s / T_;
        T* o = po + 2 * s;
        o[0] = o[1] = T(kFarAway);
        if (pq[2 * s] < 0 || pq[2 * s + 1] < 0) continue;
        const T* a = ph + 3 * (i * K + pq[2 * s]);
        const T* b = ph + 3 * (i * K + pq[2 * s + 1]);
        const T z = a[0] * b[1] - a[1] * b[0];
        if (std::abs(z) < T(kParallelSine)) continue;
        o[0] = (a[1] * b[2] - a[2] * b[1]) / z;
        o[1] = (a[2] * b[0] - a[0] * b[2]) / z;
      }
    });
  });
  return out;
}

std::vector<Tensor> PowerVertices::backward(const Tensor& g, Needs need) {
  if (!need[0]) return {Tensor(), Tensor()};
  const int64_t n = half_planes.size(0), K = half_planes.size(1), T_ = pairs.size(1);
  Tensor gh = Tensor::zeros(half_planes.shape(), g.dtype());
  dispatch_floating(g.dtype(), name, [&](auto zero) {
    using T = decltype(zero);
    const T *ph = half_planes.data<T>(), *pg = g.data<T>();
    const int32_t* pq = pairs.data<int32_t>();
    T* go = gh.data<T>();
    parallel_for(n, 16, [&](int64_t i0, int64_t i1) {
      for (int64_t i = i0; i < i1; ++i) {
        for (int64_t t = 0; t < T_; ++t) {
          const int64_t s = i * T_ + t;
          if (pq[2 * s] < 0 || pq[2 * s + 1] < 0) continue;
          const int64_t ja = i * K + pq[2 * s], jb = i * K + pq[2 * s + 1];
          const T *a = ph + 3 * ja, *b = ph + 3 * jb;
          const T z = a[0] * b[1] - a[1] * b[0];
          if (std::abs(z) < T(kParallelSine)) continue;
          const T x = (a[1] * b[2] - a[2] * b[1]) / z, y = (a[2] * b[0] - a[0] * b[2]) / z;
          // (x, y) = (X, Y) / Z with X = a1 b2 - a2 b1, Y = a2 b0 - a0 b2, Z = a0 b1 - a1 b0.
          const T gX = pg[2 * s] / z, gY = pg[2 * s + 1] / z, gZ = -(pg[2 * s] * x + pg[2 * s + 1] * y) / z;
          T *ga = go + 3 * ja, *gb = go + 3 * jb;
          ga[0] += -gY * b[2] + gZ * b[1];
          ga[1] += gX * b[2] - gZ * b[0];
          ga[2] += -gX * b[1] + gY * b[0];
          gb[0] += gY * a[2] - gZ * a[1];
          gb[1] += -gX * a[2] + gZ * a[0];
          gb[2] += gX * a[1] - gY * a[0];
        }
      }
    });
  });
  return {gh, Tensor()};
}

Tensor ReducedCellDistance::forward(const Tensor& v, const Tensor& h, const Tensor& pr) {
  check_half_planes(h, name);
  const int64_t n = h.size(0), K = h.size(1);
  check_pairs(pr, n, K, name);
  const int64_t T_ = pr.size(1);
  GEOGRAD_CHECK_SHAPE(v.defined() && v.shape() == (Shape{n, T_, 2}) && v.dtype() == h.dtype(),
                      "reduced_cell_distance: vertices must be (", n, ", ", T_, ", 2) of the half-planes' dtype, got ",
                      v.defined() ? v.shape().str() + " " + dtype_name(v.dtype()) : "undefined");
  vertices = v, half_planes = h, pairs = pr;
  argmin = Tensor::empty(Shape{n, T_}, DType::I32);
  Tensor out = Tensor::empty(Shape{n, T_}, h.dtype());
  dispatch_floating(h.dtype(), name, [&](auto zero) {
    using T = decltype(zero);
    const T *pv = v.data<T>(), *ph = h.data<T>();
    const int32_t* pq = pr.data<int32_t>();
    int32_t* pa = argmin.data<int32_t>();
    T* po = out.data<T>();
    parallel_for(n * T_, 256, [&](int64_t s0, int64_t s1) {
      for (int64_t s = s0; s < s1; ++s) {
        const int64_t i = s / T_;
        pa[s] = -1;
        const T x = pv[2 * s], y = pv[2 * s + 1];
        if (pq[2 * s] < 0 || x >= T(kFarAway) || y >= T(kFarAway)) {
          po[s] = T(kOutside);
          continue;
        }
        T best = T(kNoConstraint);
        const T* hl = ph + 3 * i * K;
        for (int64_t l = 0; l < K; ++l, hl += 3) {
          if (l == pq[2 * s] || l == pq[2 * s + 1]) continue;
          const T d = -(hl[0] * x + hl[1] * y + hl[2]);
          if (d < best) best = d, pa[s] = static_cast<int32_t>(l);
        }
        po[s] = best;
      }
    });
  });
  return out;
}

std::vector<Tensor> ReducedCellDistance::backward(const Tensor& g, Needs need) {
  const int64_t n = half_planes.size(0), K = half_planes.size(1), T_ = pairs.size(1);
  Tensor gv = Tensor::zeros(vertices.shape(), g.dtype()), gh = Tensor::zeros(half_planes.shape(), g.dtype());
  dispatch_floating(g.dtype(), name, [&](auto zero) {
    using T = decltype(zero);
    const T *pv = vertices.data<T>(), *ph = half_planes.data<T>(), *pg = g.data<T>();
    const int32_t* pa = argmin.data<int32_t>();
    T *gvo = gv.data<T>(), *gho = gh.data<T>();
    parallel_for(n, 16, [&](int64_t i0, int64_t i1) {
      for (int64_t i = i0; i < i1; ++i) {
        for (int64_t t = 0; t < T_; ++t) {
          const int64_t s = i * T_ + t;
          if (pa[s] < 0) continue;
          const T* hl = ph + 3 * (i * K + pa[s]);
          T* gl = gho + 3 * (i * K + pa[s]);
          gvo[2 * s] -= pg[s] * hl[0];
          gvo[2 * s + 1] -= pg[s] * hl[1];
          gl[0] -= pg[s] * pv[2 * s];
          gl[1] -= pg[s] * pv[2 * s + 1];
          gl[2] -= pg[s];
        }
      }
    });
  });
  return {need[0] ? gv : Tensor(), need[1] ? gh : Tensor(), Tensor()};
}

}  // namespace ops
}  // namespace geograd
