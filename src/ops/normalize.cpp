// The FusedNorm kernel (see normalize.h for the (P, A, C, B) view).
#include "geograd/ops/normalize.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "geograd/core/parallel.h"

namespace geograd::ops {

namespace {
// Rows per block: enough elements to pay for a task; a function of the shape
// only, so the block sums (and the result) do not depend on the thread count.
constexpr int64_t kBlockElems = 1 << 14;

// x as blocks of whole rows. A view with A == 1 (one row per p) is walked as
// (P * C, 1, 1, B): the same statistics in the same order, with rows of B.
struct Blocks {
  int64_t P, A, C, B, W, R, per_p, count;
  explicit Blocks(const NormView& v) {
    const bool flat = v.A == 1;
    P = flat ? v.P * v.C : v.P, A = v.A, C = flat ? 1 : v.C, B = v.B;
    W = C * B;
    R = std::max<int64_t>(1, kBlockElems / std::max<int64_t>(W, 1));
    per_p = (A + R - 1) / R;
    count = P * per_p;
  }
  int64_t p(int64_t k) const { return k / per_p; }
  int64_t row0(int64_t k) const { return p(k) * A + (k % per_p) * R; }
  int64_t rows(int64_t k) const { return std::min(R, A - (k % per_p) * R); }
  int64_t stat(int64_t k, int64_t j) const { return p(k) * C + j / B; }
};

// Calls f(k) for every block, in parallel.
template <class F>
void for_blocks(const Blocks& bl, const F& f) {
  parallel_for(bl.count, 1, [&](int64_t k0, int64_t k1) {
    for (int64_t k = k0; k < k1; ++k) f(k);
  });
}

// Per-element affine parameters: element i of x takes weight[i % K]; for the
// rows of a block that is one index per j (K divides the row, or A == 1 and the
// block is one row).
struct AffineIndex {
  int64_t K = 0, W = 0;
  bool flat = false;
  int64_t operator()(const Blocks& bl, int64_t k, int64_t j) const {
    return ((flat ? bl.row0(k) * W : 0) + j) % K;
  }
};

// Per statistic, the mean and the biased variance of x. Per block and element of
// a row: the mean and the sum of squared deviations over the block's rows (two
// sweeps of a block that stays in cache), then combined per statistic, blocks in
// order (Chan et al.'s pairwise update).
// The input as the op reads it, max(x, floor): floor 0 is the ReLU that comes
// first, -inf none (one branch-free max in the vector loops either way).
template <class T>
T input_floor(bool relu_input) {
  return relu_input ? T(0) : -std::numeric_limits<T>::infinity();
}

template <class T>
void batch_statistics(const Blocks& bl, const T* px, bool relu_input, std::vector<double>& mean,
                      std::vector<double>& var) {
  const int64_t W = bl.W;
  const T floor = input_floor<T>(relu_input);
  std::vector<double> part_mean(bl.count * W), part_m2(bl.count * W);
  for_blocks(bl, [&](int64_t k) {
    double *mu = &part_mean[k * W], *m2 = &part_m2[k * W];
    std::fill(mu, mu + W, 0.0), std::fill(m2, m2 + W, 0.0);
    const T* x0 = px + bl.row0(k) * W;
    for (int64_t a = 0; a < bl.rows(k); ++a) {
      const T* xr = x0 + a * W;
#pragma omp simd
      for (int64_t j = 0; j < W; ++j) mu[j] += std::max(xr[j], floor);
    }
    const double inv_rows = 1.0 / static_cast<double>(bl.rows(k));
    for (int64_t j = 0; j < W; ++j) mu[j] *= inv_rows;
    for (int64_t a = 0; a < bl.rows(k); ++a) {
      const T* xr = x0 + a * W;
#pragma omp simd
      for (int64_t j = 0; j < W; ++j) {
        const double d = std::max(xr[j], floor) - mu[j];
        m2[j] += d * d;
      }
    }
  });
  std::vector<double> count(mean.size(), 0.0), sq(mean.size(), 0.0);
  std::fill(mean.begin(), mean.end(), 0.0);
  for (int64_t k = 0; k < bl.count; ++k)
    for (int64_t j = 0; j < W; ++j) {
      const int64_t s = bl.stat(k, j);
      const double nb = static_cast<double>(bl.rows(k)), na = count[s], nt = na + nb;
      const double delta = part_mean[k * W + j] - mean[s];
      mean[s] += delta * nb / nt;
      sq[s] += part_m2[k * W + j] + delta * delta * na * nb / nt;
      count[s] = nt;
    }
  for (size_t s = 0; s < mean.size(); ++s) var[s] = count[s] > 0 ? sq[s] / count[s] : 0.0;
}

void check_out_param(const Tensor& t, int64_t n, DType dtype, const char* what) {
  GEOGRAD_CHECK_SHAPE(!t.defined() || (t.numel() == n && t.dtype() == dtype), "fused_norm: ", what, " ",
                      t.shape().str(), " ", dtype_name(t.dtype()), " must hold ", n, " ", dtype_name(dtype),
                      " values");
}

void check_affine(const Tensor& t, const NormView& v, DType dtype, const char* what) {
  const int64_t row = v.C * v.B;
  GEOGRAD_CHECK_SHAPE(!t.defined() || (t.dtype() == dtype && t.numel() > 0 && row % t.numel() == 0), "fused_norm: ",
                      what, " ", t.defined() ? t.shape().str() : "", " ", t.defined() ? dtype_name(t.dtype()) : "",
                      " must be ", dtype_name(dtype), " with a number of values dividing the row of ", row);
}
}  // namespace

Tensor FusedNorm::forward(const Tensor& x, const Tensor& w, const Tensor& b, const Tensor& residual) {
  GEOGRAD_CHECK_SHAPE(x.defined(), "fused_norm: input is undefined");
  GEOGRAD_CHECK_SHAPE(v.P >= 0 && v.A >= 0 && v.C >= 0 && v.B >= 0 && v.P * v.A * v.C * v.B == x.numel(),
                      "fused_norm: view (", v.P, ", ", v.A, ", ", v.C, ", ", v.B, ") does not fit input ",
                      x.shape().str());
  GEOGRAD_CHECK_SHAPE(v.A * v.B > 0 || x.numel() == 0, "fused_norm: no elements per statistic in ", x.shape().str());
  GEOGRAD_CHECK_SHAPE(eps >= 0, "fused_norm: eps must be >= 0, got ", eps);
  check_affine(w, v, x.dtype(), "weight");
  check_affine(b, v, x.dtype(), "bias");
  GEOGRAD_CHECK_SHAPE(!w.defined() || !b.defined() || w.numel() == b.numel(), "fused_norm: weight ",
                      w.shape().str(), " and bias ", b.shape().str(), " differ in size");
  GEOGRAD_CHECK_SHAPE(!residual.defined() || (residual.shape() == x.shape() && residual.dtype() == x.dtype()),
                      "fused_norm: residual ", residual.defined() ? residual.shape().str() : "", " must match input ",
                      x.shape().str(), " ", dtype_name(x.dtype()));
  const int64_t S = v.P * v.C;
  check_out_param(batch_mean, S, x.dtype(), "batch_mean");
  check_out_param(batch_var, S, x.dtype(), "batch_var");
  GEOGRAD_CHECK_SHAPE(given_mean.defined() == given_var.defined(), "fused_norm: give both given_mean and given_var");
  check_out_param(given_mean, S, x.dtype(), "given_mean");
  check_out_param(given_var, S, x.dtype(), "given_var");
  const bool plain = !w.defined() && !b.defined() && !residual.defined() && !relu;  // y is x_hat
  Tensor out = Tensor::empty(x.shape(), x.dtype());
  Tensor hat = plain || !keep ? Tensor() : Tensor::empty(x.shape(), x.dtype());
  invstd = Tensor::empty(Shape{S}, x.dtype());
  const Blocks bl(v);
  const AffineIndex ai{w.defined() ? w.numel() : b.defined() ? b.numel() : 1, bl.W, v.A == 1};
  dispatch_floating(x.dtype(), name, [&](auto zero) {
    using T = decltype(zero);
    const T* px = x.data<T>();
    const T* pw = w.defined() ? w.data<T>() : nullptr;
    const T* pb = b.defined() ? b.data<T>() : nullptr;
    const T* pr = residual.defined() ? residual.data<T>() : nullptr;
    T* py = out.data<T>();
    T* ph = hat.defined() ? hat.data<T>() : py;
    T* pinv = invstd.data<T>();
    const T floor = input_floor<T>(relu_input);
    const int64_t W = bl.W;
    std::vector<double> mean(S), var(S);
    if (given_mean.defined()) {
      for (int64_t s = 0; s < S; ++s)
        mean[s] = given_mean.data<T>()[s], var[s] = given_var.data<T>()[s];
    } else {
      batch_statistics(bl, px, relu_input, mean, var);
    }
    for (int64_t s = 0; s < S; ++s) {
      pinv[s] = static_cast<T>(1.0 / std::sqrt(var[s] + eps));
      if (batch_mean.defined()) batch_mean.data<T>()[s] = static_cast<T>(mean[s]);
      if (batch_var.defined()) batch_var.data<T>()[s] = static_cast<T>(var[s]);
    }
    for_blocks(bl, [&](int64_t k) {
      std::vector<T> m(W), is(W), sc(W, T(1)), sh(W, T(0)), no_residual(pr ? 0 : W, T(0));
      for (int64_t j = 0; j < W; ++j) {
        m[j] = static_cast<T>(mean[bl.stat(k, j)]), is[j] = pinv[bl.stat(k, j)];
        if (pw) sc[j] = pw[ai(bl, k, j)];
        if (pb) sh[j] = pb[ai(bl, k, j)];
      }
      for (int64_t a = 0; a < bl.rows(k); ++a) {
        const int64_t o = (bl.row0(k) + a) * W;
        const T* xr = px + o;
        T *hr = ph + o, *yr = py + o;
        if (plain) {
#pragma omp simd
          for (int64_t j = 0; j < W; ++j) yr[j] = (std::max(xr[j], floor) - m[j]) * is[j];
          continue;
        }
        const T* rr = pr ? pr + o : no_residual.data();
#pragma omp simd
        for (int64_t j = 0; j < W; ++j) {
          const T h = (std::max(xr[j], floor) - m[j]) * is[j];
          hr[j] = h;
          const T u = h * sc[j] + sh[j] + rr[j];
          yr[j] = relu && !(u > T(0)) ? T(0) : u;
        }
      }
    });
  });
  if (keep) {
    xhat = plain ? out.detach() : hat;
    weight = w.defined() ? w.detach() : Tensor();
    y = relu ? out.detach() : Tensor();
    input = relu_input ? x.detach() : Tensor();
    has_bias = b.defined(), has_residual = residual.defined();
    affine_size = ai.K;
    if (b.defined()) bias_shape = b.shape();
  }
  return out;
}

std::vector<Tensor> FusedNorm::backward(const Tensor& g, Needs needs) {
  const Blocks bl(v);
  const int64_t S = v.P * v.C, W = bl.W;
  const int64_t K = affine_size;
  const bool need_dw = weight.defined() && needs[1], need_db = has_bias && needs[2];
  const bool need_dr = has_residual && needs[3];
  const bool fixed_stats = given_mean.defined();
  const AffineIndex ai{K, W, v.A == 1};
  Tensor gx = Tensor::empty(g.shape(), g.dtype());
  Tensor gw = need_dw ? Tensor::zeros(weight.shape(), g.dtype()) : Tensor();
  Tensor gb = need_db ? Tensor::zeros(bias_shape, g.dtype()) : Tensor();
  // The gradient before the ReLU (g where y > 0), which is also the residual's.
  Tensor gu = relu ? Tensor::empty(g.shape(), g.dtype()) : g;
  dispatch_floating(g.dtype(), name, [&](auto zero) {
    using T = decltype(zero);
    if (relu) {
      const T *pg = g.data<T>(), *py = y.data<T>();
      T* pu = gu.data<T>();
      parallel_for(g.numel(), 1 << 15, [=](int64_t i0, int64_t i1) {  // by value: no aliasing of the pointers
#pragma omp simd
        for (int64_t i = i0; i < i1; ++i) {
          const T gi = pg[i];  // loaded unconditionally, so the select vectorises
          pu[i] = py[i] > T(0) ? gi : T(0);
        }
      });
    }
    const T *pg = gu.data<T>(), *ph = xhat.data<T>(), *pinv = invstd.data<T>();
    const T* pw = weight.defined() ? weight.data<T>() : nullptr;
    const T* px = relu_input ? input.data<T>() : nullptr;
    T* po = gx.data<T>();
    const double n = static_cast<double>(std::max<int64_t>(1, v.A * v.B));
    std::vector<double> sum_g(bl.count * W), sum_gh(bl.count * W);
    for_blocks(bl, [&](int64_t k) {
      double *a1 = &sum_g[k * W], *a2 = &sum_gh[k * W];
      std::fill(a1, a1 + W, 0.0), std::fill(a2, a2 + W, 0.0);
      for (int64_t a = 0; a < bl.rows(k); ++a) {
        const T *gr = pg + (bl.row0(k) + a) * W, *hr = ph + (bl.row0(k) + a) * W;
#pragma omp simd
        for (int64_t j = 0; j < W; ++j) a1[j] += gr[j], a2[j] += gr[j] * hr[j];
      }
    });
    std::vector<double> sg(S, 0.0), sgh(S, 0.0), dw(K, 0.0), db(K, 0.0);
    for (int64_t k = 0; k < bl.count; ++k)
      for (int64_t j = 0; j < W; ++j) {
        const int64_t i = ai(bl, k, j), s = bl.stat(k, j);
        const double wj = pw ? pw[i] : 1.0, a1 = sum_g[k * W + j], a2 = sum_gh[k * W + j];
        db[i] += a1, dw[i] += a2;
        if (!fixed_stats) sg[s] += wj * a1, sgh[s] += wj * a2;  // given statistics are constants
      }
    if (need_dw) std::transform(dw.begin(), dw.end(), gw.data<T>(), [](double d) { return static_cast<T>(d); });
    if (need_db) std::transform(db.begin(), db.end(), gb.data<T>(), [](double d) { return static_cast<T>(d); });
    for_blocks(bl, [&](int64_t k) {
      std::vector<T> is(W), mg(W), mgh(W), wj(W, T(1));
      for (int64_t j = 0; j < W; ++j) {
        const int64_t s = bl.stat(k, j);
        is[j] = pinv[s], mg[j] = static_cast<T>(sg[s] / n), mgh[j] = static_cast<T>(sgh[s] / n);
        if (pw) wj[j] = pw[ai(bl, k, j)];
      }
      for (int64_t a = 0; a < bl.rows(k); ++a) {
        const int64_t o = (bl.row0(k) + a) * W;
        const T *gr = pg + o, *hr = ph + o;
        T* out = po + o;
#pragma omp simd
        for (int64_t j = 0; j < W; ++j) out[j] = is[j] * (gr[j] * wj[j] - mg[j] - hr[j] * mgh[j]);
        if (px) {  // through the input ReLU
          const T* xr = px + o;
#pragma omp simd
          for (int64_t j = 0; j < W; ++j) {
            const T d = out[j];
            out[j] = xr[j] > T(0) ? d : T(0);
          }
        }
      }
    });
  });
  return {gx, gw, gb, need_dr ? gu : Tensor()};
}

}  // namespace geograd::ops

namespace geograd {

Tensor fused_norm(const Tensor& x, const ops::NormView& v, const Tensor& weight, const Tensor& bias, double eps,
                  const NormFusion& fused, const NormStats& stats) {
  ops::FusedNorm op;
  op.v = v, op.eps = eps, op.relu = fused.relu, op.relu_input = fused.relu_input;
  (stats.given ? op.given_mean : op.batch_mean) = stats.mean;
  (stats.given ? op.given_var : op.batch_var) = stats.var;
  op.keep = grad_enabled() && (x.requires_grad() || (weight.defined() && weight.requires_grad()) ||
                               (bias.defined() && bias.requires_grad()) ||
                               (fused.residual.defined() && fused.residual.requires_grad()));
  return record(op, x, weight, bias, fused.residual);
}

Tensor standardize(const Tensor& x, const ops::NormView& v, double eps) {
  return fused_norm(x, v, Tensor(), Tensor(), eps);
}

}  // namespace geograd
