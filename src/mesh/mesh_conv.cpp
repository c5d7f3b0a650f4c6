#include "geograd/mesh/mesh_conv.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "geograd/tensor/kernels.h"

namespace geograd::ops {
namespace {

constexpr int64_t kTaps = 5;
// Rows per block: the 5C-wide block stays near L2 size. Fixed by the shapes
// alone, so results do not depend on the thread count.
constexpr int64_t kBlockBytes = int64_t{1} << 19;
// Backward sums dW over at most this many groups of meshes, one partial each
// (more groups: more parallelism, but every partial is zeroed and summed).
constexpr int64_t kMaxGroups = 4;
// Multiply-adds a parallel chunk needs to pay for waking a thread.
constexpr double kMinChunkWork = 1 << 21;

int64_t grain_for(double work_per_item) {
  return std::max<int64_t>(1, static_cast<int64_t>(std::ceil(kMinChunkWork / std::max(work_per_item, 1.0))));
}

struct ConvDims {
  int64_t B, E, C, O, K;  // K = 5C, the width of a block row
  int64_t rows;           // rows per block
  int64_t blocks;         // blocks per mesh
};

ConvDims conv_dims(const Tensor& x, const Tensor& w) {
  ConvDims d{x.size(0), x.size(1), x.size(2), w.size(0), kTaps * x.size(2), 0, 0};
  const int64_t row_bytes = std::max<int64_t>(d.K, 1) * static_cast<int64_t>(dtype_size(x.dtype()));
  d.rows = std::clamp<int64_t>(kBlockBytes / row_bytes, 32, 512);
  d.blocks = (d.E + d.rows - 1) / d.rows;
  return d;
}

void check_inputs(const Tensor& x, const Tensor& nb, const Tensor& w, const Tensor& bias) {
  GEOGRAD_CHECK_SHAPE(x.dim() == 3 && is_floating(x.dtype()), "mesh_conv: x must be a float (B, E, C) tensor, got ",
                      x.shape().str(), " ", dtype_name(x.dtype()));
  const int64_t B = x.size(0), E = x.size(1), C = x.size(2);
  GEOGRAD_CHECK_SHAPE(nb.dtype() == DType::I32 && nb.dim() == 3 && nb.size(0) == B && nb.size(1) == E && nb.size(2) == 4,
                      "mesh_conv: gemm must be int32 (B, E, 4) = (", B, ", ", E, ", 4) for x ", x.shape().str(),
                      ", got ", nb.shape().str(), " ", dtype_name(nb.dtype()));
  GEOGRAD_CHECK_SHAPE(w.dim() == 2 && w.size(1) == kTaps * C && w.dtype() == x.dtype(),
                      "mesh_conv: weight must be (O, 5C) = (O, ", kTaps * C, ") ", dtype_name(x.dtype()), ", got ",
                      w.shape().str(), " ", dtype_name(w.dtype()),
                      " (a PyTorch Conv2d weight (O, C, 1, 5) reshapes to it)");
  if (bias.defined())
    GEOGRAD_CHECK_SHAPE(bias.dim() == 1 && bias.size(0) == w.size(0) && bias.dtype() == x.dtype(),
                        "mesh_conv: bias must be (", w.size(0), ") ", dtype_name(x.dtype()), ", got ",
                        bias.shape().str(), " ", dtype_name(bias.dtype()));
  const int32_t* p = nb.data<int32_t>();
  for (int64_t i = 0; i < nb.numel(); ++i)
    GEOGRAD_CHECK_SHAPE(p[i] >= -1 && p[i] < E, "mesh_conv: gemm[", i / (4 * E), "][", (i / 4) % E, "][", i % 4,
                        "] = ", p[i], " is not an edge of a mesh with ", E,
                        " rows (use -1 for a missing neighbour)");
}

// Scratch owned by the calling thread and kept between calls: no allocation per block.
template <class T>
T* scratch(int slot, int64_t n) {
  thread_local std::vector<T> buffers[3];
  auto& b = buffers[slot];
  if (static_cast<int64_t>(b.size()) < n) b.resize(static_cast<size_t>(n));
  return b.data();
}

// The four neighbour rows of edge r (zero row for a missing one).
template <class T>
struct Ring {
  const T *a, *b, *c, *d;
  Ring(const T* xm, const int32_t* n, const T* zero, int64_t C)
      : a(n[0] < 0 ? zero : xm + n[0] * C),
        b(n[1] < 0 ? zero : xm + n[1] * C),
        c(n[2] < 0 ? zero : xm + n[2] * C),
        d(n[3] < 0 ? zero : xm + n[3] * C) {}
};

// s: rows [r0, r1) of one mesh as 5C-wide rows, tap-major:
// s[(r - r0) * 5C + k * C + c], so every tap is a contiguous vector of channels.
// xm: the mesh's (E, C) features, nm: its (E, 4) neighbours.
template <class T>
void gather_block(const T* xm, const int32_t* nm, const T* zero, int64_t C, int64_t r0, int64_t r1, T* s) {
  for (int64_t r = r0; r < r1; ++r) {
    const Ring<T> n(xm, nm + 4 * r, zero, C);
    const T* xe = xm + r * C;
    T* o = s + (r - r0) * kTaps * C;
    T *o1 = o + C, *o2 = o + 2 * C, *o3 = o + 3 * C, *o4 = o + 4 * C;
#pragma omp simd  // s is scratch: it aliases no input row
    for (int64_t c = 0; c < C; ++c) {
      o[c] = xe[c];
      o1[c] = n.a[c] + n.c[c];
      o2[c] = n.b[c] + n.d[c];
      o3[c] = std::abs(n.a[c] - n.c[c]);
      o4[c] = std::abs(n.b[c] - n.d[c]);
    }
  }
}

template <class T>
T sign(T v) {
  return static_cast<T>((v > T(0)) - (v < T(0)));
}

// to += plus + sign(u - v) * q over C channels (minus: - sign(u - v) * q).
template <class T>
void add_abs_share(T* to, const T* plus, const T* q, const T* u, const T* v, T side, int64_t C) {
#pragma omp simd  // `to` is a row of dX: it aliases neither the rows of x nor the scratch
  for (int64_t c = 0; c < C; ++c) to[c] += plus[c] + side * sign(u[c] - v[c]) * q[c];
}

// dxm (E, C) += what rows [r0, r1) send back, given ds, the gradient of their
// 5C-wide rows. A missing neighbour's share goes to `sink` and is dropped. Each
// destination row is its own loop, so rows that coincide (the sink) stay exact.
template <class T>
void scatter_block(const T* xm, const int32_t* nm, const T* zero, int64_t C, int64_t r0, int64_t r1, const T* ds,
                   T* dxm, T* sink) {
  for (int64_t r = r0; r < r1; ++r) {
    const int32_t* nr = nm + 4 * r;
    const Ring<T> n(xm, nr, zero, C);
    const T* q = ds + (r - r0) * kTaps * C;
    const T *q1 = q + C, *q2 = q + 2 * C, *q3 = q + 3 * C, *q4 = q + 4 * C;
    T* de = dxm + r * C;
#pragma omp simd
    for (int64_t c = 0; c < C; ++c) de[c] += q[c];
    add_abs_share(nr[0] < 0 ? sink : dxm + nr[0] * C, q1, q3, n.a, n.c, T(1), C);
    add_abs_share(nr[2] < 0 ? sink : dxm + nr[2] * C, q1, q3, n.a, n.c, T(-1), C);
    add_abs_share(nr[1] < 0 ? sink : dxm + nr[1] * C, q2, q4, n.b, n.d, T(1), C);
    add_abs_share(nr[3] < 0 ? sink : dxm + nr[3] * C, q2, q4, n.b, n.d, T(-1), C);
  }
}

// The weight's columns between the reference's order (c * 5 + k) and the
// blocks' tap-major order (k * C + c): to_taps picks w[o][c * 5 + k] into
// out[o][k * C + c]; !to_taps is the inverse.
template <class T>
void permute_taps(const T* w, T* out, int64_t O, int64_t C, bool to_taps) {
  for (int64_t o = 0; o < O; ++o)
    for (int64_t c = 0; c < C; ++c)
      for (int64_t k = 0; k < kTaps; ++k) {
        const int64_t ref = o * kTaps * C + c * kTaps + k, tap = o * kTaps * C + k * C + c;
        if (to_taps) out[tap] = w[ref];
        else out[ref] = w[tap];
      }
}

}  // namespace

Tensor MeshConv::forward(const Tensor& input, const Tensor& neighbours, const Tensor& weight, const Tensor& bias) {
  check_inputs(input, neighbours, weight, bias);
  x = input, gemm = neighbours, has_bias = bias.defined();
  const ConvDims d = conv_dims(x, weight);
  Tensor out = Tensor::empty(Shape{d.B, d.E, d.O}, x.dtype());
  w_taps = Tensor::empty(weight.shape(), x.dtype());
  dispatch_floating(x.dtype(), name, [&](auto zero_value) {
    using T = decltype(zero_value);
    const T* px = x.data<T>();
    permute_taps(weight.data<T>(), w_taps.data<T>(), d.O, d.C, true);
    const T* pw = w_taps.data<T>();
    const T* pb = has_bias ? bias.data<T>() : nullptr;
    const int32_t* pn = gemm.data<int32_t>();
    T* po = out.data<T>();
    const std::vector<T> zero(static_cast<size_t>(d.C), T(0));
    const kernels::SharedB<T> wt(true, d.K, d.O, pw, d.K, std::min(d.rows, d.E));  // op(B) = W^T
    const double block_work = static_cast<double>(std::min(d.rows, d.E)) * d.K * d.O;
    parallel_for(d.B * d.blocks, grain_for(block_work), [&](int64_t i0, int64_t i1) {
      T* s = scratch<T>(0, d.rows * d.K);
      for (int64_t i = i0; i < i1; ++i) {
        const int64_t b = i / d.blocks, r0 = (i % d.blocks) * d.rows, r1 = std::min(d.E, r0 + d.rows);
        T* om = po + (b * d.E + r0) * d.O;
        gather_block(px + b * d.E * d.C, pn + b * d.E * 4, zero.data(), d.C, r0, r1, s);
        if (pb)
          for (int64_t r = 0; r < r1 - r0; ++r) std::copy(pb, pb + d.O, om + r * d.O);
        wt.gemm(false, r1 - r0, T(1), s, d.K, pb ? T(1) : T(0), om, d.O);
      }
    });
  });
  return out;
}

std::vector<Tensor> MeshConv::backward(const Tensor& g, Needs need) {
  const ConvDims d = conv_dims(x, w_taps);
  const bool want_x = need[0], want_w = need[2], want_b = has_bias && need[3];
  const int64_t groups = std::max<int64_t>(1, std::min(d.B, kMaxGroups));
  Tensor gx, gw, gb;
  dispatch_floating(x.dtype(), name, [&](auto zero_value) {
    using T = decltype(zero_value);
    const T* px = x.data<T>();
    const T* pw = w_taps.data<T>();
    const T* pg = g.data<T>();
    const int32_t* pn = gemm.data<int32_t>();
    if (want_x) gx = Tensor::zeros(x.shape(), x.dtype());
    Tensor part_w = want_w ? Tensor::zeros(Shape{groups, d.O, d.K}, x.dtype()) : Tensor();
    Tensor part_b = want_b ? Tensor::zeros(Shape{groups, d.O}, x.dtype()) : Tensor();
    const std::vector<T> zero(static_cast<size_t>(d.C), T(0));
    const kernels::SharedB<T> wb(false, d.O, d.K, pw, d.K, std::min(d.rows, d.E));
    const double group_work = 2.0 * d.B / groups * d.E * d.K * d.O;
    parallel_for(groups, grain_for(group_work), [&](int64_t g0, int64_t g1) {
      T* s = scratch<T>(0, d.rows * d.K);
      T* ds = scratch<T>(1, d.rows * d.K);
      T* sink = scratch<T>(2, d.C);
      for (int64_t grp = g0; grp < g1; ++grp) {
        T* dw = want_w ? part_w.data<T>() + grp * d.O * d.K : nullptr;
        T* dbias = want_b ? part_b.data<T>() + grp * d.O : nullptr;
        for (int64_t b = d.B * grp / groups; b < d.B * (grp + 1) / groups; ++b) {
          const T* xm = px + b * d.E * d.C;
          const int32_t* nm = pn + b * d.E * 4;
          for (int64_t blk = 0; blk < d.blocks; ++blk) {
            const int64_t r0 = blk * d.rows, r1 = std::min(d.E, r0 + d.rows), n = r1 - r0;
            const T* gm = pg + (b * d.E + r0) * d.O;
            if (dw) {  // dW += G^T S, S recomputed
              gather_block(xm, nm, zero.data(), d.C, r0, r1, s);
              kernels::gemm<T>(true, false, d.O, d.K, n, T(1), gm, d.O, s, d.K, T(1), dw, d.K);
            }
            if (dbias)
              for (int64_t r = 0; r < n; ++r)
                for (int64_t o = 0; o < d.O; ++o) dbias[o] += gm[r * d.O + o];
            if (want_x) {  // dS = G W, then back through the symmetric functions
              wb.gemm(false, n, T(1), gm, d.O, T(0), ds, d.K);
              scatter_block(xm, nm, zero.data(), d.C, r0, r1, ds, gx.data<T>() + b * d.E * d.C, sink);
            }
          }
        }
      }
    });
    // Sum the group partials in group order.
    auto reduce = [&](const Tensor& parts, const Shape& shape) {
      Tensor out = Tensor::empty(shape, x.dtype());
      const int64_t n = out.numel();
      const T* p = parts.data<T>();
      T* o = out.data<T>();
      parallel_for(n, kernels::kElementwiseGrain, [&](int64_t i0, int64_t i1) {
        for (int64_t i = i0; i < i1; ++i) {
          T acc = p[i];
          for (int64_t k = 1; k < groups; ++k) acc += p[k * n + i];
          o[i] = acc;
        }
      });
      return out;
    };
    if (want_w) {
      const Tensor taps = reduce(part_w, w_taps.shape());
      gw = Tensor::empty(w_taps.shape(), x.dtype());
      permute_taps(taps.data<T>(), gw.data<T>(), d.O, d.C, false);
    }
    if (want_b) gb = reduce(part_b, Shape{d.O});
  });
  return {gx, Tensor(), gw, gb};
}

}  // namespace geograd::ops
