// The fused EdgeConvMax kernel (BN over all B*N*k edge entries + LeakyReLU + max
// over k), forward and backward. Work is split into tasks (sample b, block of
// channels): each task walks its points in order and writes per-sample partial
// sums, which are then added in sample order, so results do not depend on the
// thread count.
//
// Backward. With y_ik = P[idx_ik] + Q_i (per channel), yhat = (y - mean) * invstd,
// z = gamma * yhat + beta, out_i = act(z_i,sel) and h_i = g_i * act'(z_i,sel):
// dL/dz is h at the selected entry and 0 at the other k-1 entries, so
//   dbeta  = sum_i h_i,     dgamma = sum_i h_i * yhat_i,sel
// and BN's backward over the n = B*N*k entries (a = gamma * invstd) gives, at
// every entry,
//   dy_ik = a * dz_ik - a * dbeta / n - a * invstd * dgamma / n * (y_ik - mean)
// (train; the last two terms vanish in eval, where the statistics are constants).
// y at the selected entries is saved by forward (ysel); the dense part is
// recomputed from P and Q entry by entry and scattered:
//   dQ_i += dy_ik,  dP[idx_ik] += dy_ik.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <type_traits>
#include <vector>

#include "geograd/core/parallel.h"
#include "geograd/ops/index_util.h"
#include "geograd/points/edge_conv.h"

namespace geograd::ops {

namespace {
constexpr int64_t kChannelBlock = 64;

std::string str(const Tensor& t) { return t.defined() ? t.shape().str() : "undefined"; }

// Calls body(b, c0, c1) for every (sample, channel block), in parallel.
template <class Body>
void for_each_task(int64_t B, int64_t C, const Body& body) {
  const int64_t blocks = (C + kChannelBlock - 1) / kChannelBlock;
  parallel_for(B * blocks, 1, [&](int64_t t0, int64_t t1) {
    for (int64_t t = t0; t < t1; ++t) {
      const int64_t c0 = (t % blocks) * kChannelBlock;
      body(t / blocks, c0, std::min(C, c0 + kChannelBlock));
    }
  });
}

// One point, channels [c, c + W): over its k neighbours j = I[kk], the max of
// v = sign * y with y = P[j] + q (ties keep the smaller kk) -> out = sign * max,
// sel = its kk; with stats, adds sum_kk (y - pivot) and sum_kk (y - pivot)^2
// (summed over kk in T, then in double) to acc1, acc2. The lanes are GCC/Clang
// vectors (W channels of one register): GCC leaves the value-and-index select of
// the plain loop scalar.
template <class T>
using IndexOf = std::conditional_t<sizeof(T) == 4, int32_t, int64_t>;  // same-width lane type for selects

#if defined(__GNUC__)
constexpr int64_t kLanes = 64 / 4;  // floats per 512-bit register
template <bool stats, class T>
inline void max_over_k_lanes(const T* P, const T* q, const int32_t* I, int64_t K, int64_t C, const T* sign,
                             const T* pivot, T* out, int32_t* sel, double* acc1, double* acc2) {
  constexpr int64_t W = kLanes;
  typedef T V __attribute__((vector_size(W * sizeof(T))));
  typedef IndexOf<T> VI __attribute__((vector_size(W * sizeof(T))));
  auto load = [](const T* x) {
    V v;
    std::memcpy(&v, x, sizeof v);
    return v;
  };
  const V qv = load(q), sg = load(sign), pv = load(pivot);
  V y = load(P + int64_t{I[0]} * C) + qv, best = sg * y, d1 = y - pv, d2 = d1 * d1;
  VI arg = {};
  for (int64_t k = 1; k < K; ++k) {
    y = load(P + int64_t{I[k]} * C) + qv;
    const V v = sg * y;
    if constexpr (stats) {
      const V d = y - pv;
      d1 += d, d2 += d * d;
    }
    const VI gt = v > best;  // strict: ties keep the smaller k
    best = gt ? v : best;
    arg = gt ? VI{} + static_cast<IndexOf<T>>(k) : arg;
  }
  for (int64_t c = 0; c < W; ++c) {
    out[c] = sg[c] * best[c], sel[c] = static_cast<int32_t>(arg[c]);
    if constexpr (stats) acc1[c] += double(d1[c]), acc2[c] += double(d2[c]);
  }
}
#endif  // otherwise every channel takes max_over_k_one

// The same for one channel.
template <bool stats, class T>
inline void max_over_k_one(const T* P, const T* q, const int32_t* I, int64_t K, int64_t C, const T* sign,
                           const T* pivot, T* out, int32_t* sel, double* acc1, double* acc2) {
  T y = P[int64_t{I[0]} * C] + *q, best = *sign * y, d1 = y - *pivot, d2 = d1 * d1;
  int32_t arg = 0;
  for (int64_t k = 1; k < K; ++k) {
    y = P[int64_t{I[k]} * C] + *q;
    const T v = *sign * y;
    if constexpr (stats) {
      const T d = y - *pivot;
      d1 += d, d2 += d * d;
    }
    if (v > best) best = v, arg = static_cast<int32_t>(k);
  }
  *out = *sign * best, *sel = arg;
  if constexpr (stats) *acc1 += double(d1), *acc2 += double(d2);
}

// `rows` rows of C: y = act(gamma * ((x - mean) * invstd) + beta). Restrict-
// qualified (y is not x) and with the slope by value, so the loop vectorises.
template <class T>
void bn_act_rows(const T* __restrict x, T* __restrict y, int64_t rows, int64_t C, const T* __restrict gamma,
                 const T* __restrict beta, const T* __restrict mean, const T* __restrict invstd, const T slope) {
  for (int64_t r = 0; r < rows; ++r, x += C, y += C)
    for (int64_t c = 0; c < C; ++c) {
      const T z = gamma[c] * ((x[c] - mean[c]) * invstd[c]) + beta[c];
      y[c] = z > T(0) ? z : slope * z;
    }
}

// sum over b of part[b * C + c], in b order.
std::vector<double> sum_samples(const std::vector<double>& part, int64_t B, int64_t C) {
  std::vector<double> s(C, 0.0);
  for (int64_t b = 0; b < B; ++b)
    for (int64_t c = 0; c < C; ++c) s[c] += part[b * C + c];
  return s;
}

void check_param(const Tensor& t, int64_t C, const Tensor& p, const char* what) {
  GEOGRAD_CHECK_SHAPE(t.defined() && t.dim() == 1 && t.size(0) == C && t.dtype() == p.dtype(), "edge_conv_max: ", what,
                      " ", str(t), " must be (", C, ") ", dtype_name(p.dtype()), " for p ", p.shape().str());
}
}  // namespace

Tensor EdgeConvMax::forward(const Tensor& p_in, const Tensor& q_in, const Tensor& idx_in, const Tensor& gamma_in,
                            const Tensor& beta_in) {
  GEOGRAD_CHECK_SHAPE(p_in.defined() && p_in.dim() == 3, "edge_conv_max: p must be (B, N, C'), got ", str(p_in));
  GEOGRAD_CHECK_SHAPE(q_in.defined() && q_in.shape() == p_in.shape() && q_in.dtype() == p_in.dtype(),
                      "edge_conv_max: q ", str(q_in), " must match p ", p_in.shape().str(), " ",
                      dtype_name(p_in.dtype()));
  const int64_t B = p_in.size(0), N = p_in.size(1), C = p_in.size(2);
  GEOGRAD_CHECK_SHAPE(idx_in.defined() && idx_in.dim() == 3 && idx_in.size(0) == B && idx_in.size(1) == N &&
                          idx_in.size(2) >= 1,
                      "edge_conv_max: idx must be (B, N, k) = (", B, ", ", N, ", k >= 1) for p ", p_in.shape().str(),
                      ", got ", str(idx_in));
  detail::check_indices(idx_in, N, "edge_conv_max (idx: neighbours among the " + std::to_string(N) + " points)");
  check_param(gamma_in, C, p_in, "gamma");
  check_param(beta_in, C, p_in, "beta");
  GEOGRAD_CHECK_SHAPE(running_mean.defined() == running_var.defined(),
                      "edge_conv_max: give both running_mean and running_var, or neither");
  if (running_mean.defined()) {
    check_param(running_mean, C, p_in, "running_mean");
    check_param(running_var, C, p_in, "running_var");
  }
  GEOGRAD_CHECK(training || running_mean.defined(), "edge_conv_max: eval mode needs running statistics");
  const int64_t K = idx_in.size(2), n = B * N * K;
  GEOGRAD_CHECK_SHAPE(!training || n > 1, "edge_conv_max: expected more than 1 value per channel when training, got p ",
                      p_in.shape().str(), " with k = ", K);
  p = p_in, q = q_in, idx = idx_in, gamma = gamma_in, beta = beta_in;
  ysel = Tensor::empty(p.shape(), p.dtype());
  Tensor out = Tensor::empty(p.shape(), p.dtype());
  sel = Tensor::empty(p.shape(), DType::I32);
  mean = Tensor::empty(Shape{C}, p.dtype());
  invstd = Tensor::empty(Shape{C}, p.dtype());

  dispatch_floating(p.dtype(), name, [&](auto zero) {
    using T = decltype(zero);
    const T *pp = p.data<T>(), *pq = q.data<T>(), *pg = gamma.data<T>(), *pb = beta.data<T>();
    const int32_t* pi = idx.data<int32_t>();
    T* po = ysel.data<T>();  // pass 1 writes y at the selected k here
    int32_t* ps = sel.data<int32_t>();
    // Sums are of y - pivot (the first entry's y): a one-pass variance without
    // cancellation when |mean| >> sigma. Per point they are summed over k in T,
    // then added in double.
    std::vector<T> pivot(C), sign(C);
    for (int64_t c = 0; c < C; ++c) pivot[c] = pp[pi[0] * C + c] + pq[c], sign[c] = pg[c] >= T(0) ? T(1) : T(-1);
    std::vector<double> s1(training ? B * C : 0), s2(training ? B * C : 0);

    // Pass 1: max over k of sign * y per (b, i, c) (the min of y where gamma < 0),
    // kept in ysel (for backward); the sums only in training (a compile-time switch).
    auto pass1 = [&](auto with_stats) {
      constexpr bool stats = decltype(with_stats)::value;
      for_each_task(B, C, [&](int64_t b, int64_t c0, int64_t c1) {
        const T *P = pp + b * N * C, *Q = pq + b * N * C;
        const int32_t* I = pi + b * N * K;
        double acc1[kChannelBlock] = {}, acc2[kChannelBlock] = {};
        for (int64_t i = 0; i < N; ++i) {
          const int64_t o = (b * N + i) * C;
          int64_t c = c0;
#if defined(__GNUC__)
          for (; c + kLanes <= c1; c += kLanes)
            max_over_k_lanes<stats>(P + c, Q + i * C + c, I + i * K, K, C, sign.data() + c, pivot.data() + c,
                                      po + o + c, ps + o + c, acc1 + (c - c0), acc2 + (c - c0));
#endif
          for (; c < c1; ++c)
            max_over_k_one<stats>(P + c, Q + i * C + c, I + i * K, K, C, sign.data() + c, pivot.data() + c, po + o + c,
                                 ps + o + c, acc1 + (c - c0), acc2 + (c - c0));
        }
        if constexpr (stats)
          for (int64_t c = c0; c < c1; ++c) s1[b * C + c] = acc1[c - c0], s2[b * C + c] = acc2[c - c0];
      });
    };
    if (training) pass1(std::true_type{});
    else pass1(std::false_type{});

    T *pm = mean.data<T>(), *pv = invstd.data<T>();
    if (training) {
      const std::vector<double> S1 = sum_samples(s1, B, C), S2 = sum_samples(s2, B, C);
      const double unbiased = double(n) / double(n - 1);
      for (int64_t c = 0; c < C; ++c) {
        const double d = S1[c] / double(n), var = std::max(0.0, S2[c] / double(n) - d * d);
        pm[c] = static_cast<T>(double(pivot[c]) + d);
        pv[c] = static_cast<T>(1.0 / std::sqrt(var + eps));
        if (running_mean.defined()) {
          T *rm = running_mean.data<T>(), *rv = running_var.data<T>();
          rm[c] = static_cast<T>((1 - momentum) * double(rm[c]) + momentum * (double(pivot[c]) + d));
          rv[c] = static_cast<T>((1 - momentum) * double(rv[c]) + momentum * var * unbiased);
        }
      }
    } else {
      const T *rm = running_mean.data<T>(), *rv = running_var.data<T>();
      for (int64_t c = 0; c < C; ++c) pm[c] = rm[c], pv[c] = T(1) / std::sqrt(rv[c] + T(eps));
    }

    // Pass 2: BN and the activation of the selected entry.
    const T sl = static_cast<T>(slope);
    T* pout = out.data<T>();
    parallel_for(B * N, 256, [&](int64_t r0, int64_t r1) {
      bn_act_rows(po + r0 * C, pout + r0 * C, r1 - r0, C, pg, pb, pm, pv, sl);
    });
  });
  return out;
}

std::vector<Tensor> EdgeConvMax::backward(const Tensor& g, Needs need) {
  const int64_t B = p.size(0), N = p.size(1), C = p.size(2), K = idx.size(2), n = B * N * K;
  Tensor dp, dq, dgamma, dbeta;
  dispatch_floating(p.dtype(), name, [&](auto zero) {
    using T = decltype(zero);
    const T *pp = p.data<T>(), *pq = q.data<T>(), *pg = gamma.data<T>(), *pb = beta.data<T>(), *pgo = g.data<T>();
    const T *pm = mean.data<T>(), *pv = invstd.data<T>(), *py = ysel.data<T>(), sl = static_cast<T>(slope);
    const int32_t *pi = idx.data<int32_t>(), *ps = sel.data<int32_t>();

    // h = g * act'(z) at the selected entries, and the per-sample partials of dbeta, dgamma.
    Tensor h = Tensor::empty(p.shape(), p.dtype());
    T* ph = h.data<T>();
    std::vector<double> hb(B * C), hg(B * C);
    for_each_task(B, C, [&](int64_t b, int64_t c0, int64_t c1) {
      double accb[kChannelBlock] = {}, accg[kChannelBlock] = {};
      for (int64_t i = 0; i < N; ++i) {
        const int64_t r = b * N + i;
        for (int64_t c = c0; c < c1; ++c) {
          const T yhat = (py[r * C + c] - pm[c]) * pv[c];
          const T hv = pgo[r * C + c] * (pg[c] * yhat + pb[c] > T(0) ? T(1) : sl);
          ph[r * C + c] = hv;
          accb[c - c0] += double(hv);
          accg[c - c0] += double(hv) * double(yhat);
        }
      }
      for (int64_t c = c0; c < c1; ++c) hb[b * C + c] = accb[c - c0], hg[b * C + c] = accg[c - c0];
    });
    const std::vector<double> sb = sum_samples(hb, B, C), sg = sum_samples(hg, B, C);
    if (need[3]) {
      dgamma = Tensor::empty(Shape{C}, p.dtype());
      for (int64_t c = 0; c < C; ++c) dgamma.data<T>()[c] = static_cast<T>(sg[c]);
    }
    if (need[4]) {
      dbeta = Tensor::empty(Shape{C}, p.dtype());
      for (int64_t c = 0; c < C; ++c) dbeta.data<T>()[c] = static_cast<T>(sb[c]);
    }
    if (!need[0] && !need[1]) return;

    // dy_ik = a * dz_ik + k0 - k1 * (y_ik - mean): the batch-statistics terms (train only).
    std::vector<T> a(C), k0(C, T(0)), k1(C, T(0));
    for (int64_t c = 0; c < C; ++c) {
      a[c] = pg[c] * pv[c];
      if (training) {
        k0[c] = static_cast<T>(-double(a[c]) * sb[c] / double(n));
        k1[c] = static_cast<T>(double(a[c]) * double(pv[c]) * sg[c] / double(n));
      }
    }
    dp = Tensor::zeros(p.shape(), p.dtype());
    dq = Tensor::empty(p.shape(), p.dtype());
    T *pdp = dp.data<T>(), *pdq = dq.data<T>();
    for_each_task(B, C, [&](int64_t b, int64_t c0, int64_t c1) {
      T* dP = pdp + b * N * C;
      const T* P = pp + b * N * C;
      const int32_t* I = pi + b * N * K;
      for (int64_t i = 0; i < N; ++i) {
        const int64_t r = b * N + i;
        T* dqi = pdq + r * C;
        const T* qi = pq + r * C;
        T qm[kChannelBlock];  // q_i - mean: y - mean without cancellation
        for (int64_t c = c0; c < c1; ++c) dqi[c] = T(0), qm[c - c0] = qi[c] - pm[c];
        if (training)
          for (int64_t k = 0; k < K; ++k) {
            const int64_t j = I[i * K + k];
            for (int64_t c = c0; c < c1; ++c) {
              const T dy = k0[c] - k1[c] * (P[j * C + c] + qm[c - c0]);
              dqi[c] += dy;
              dP[j * C + c] += dy;
            }
          }
        for (int64_t c = c0; c < c1; ++c) {
          const T v = a[c] * ph[r * C + c];
          dqi[c] += v;
          dP[int64_t{I[i * K + ps[r * C + c]]} * C + c] += v;
        }
      }
    });
  });
  return {need[0] ? dp : Tensor(), need[1] ? dq : Tensor(), Tensor(), dgamma, dbeta};
}

}  // namespace geograd::ops
