#include "geograd/tensor/kernels.h"

#include <Eigen/Core>
#include <type_traits>
#include <vector>

#include "geograd/tensor/gemm_bf16.h"

namespace geograd::kernels {

namespace {
// Strides of a contiguous tensor of this shape.
std::array<int64_t, Shape::kMaxRank> contiguous_strides(const Shape& s) {
  std::array<int64_t, Shape::kMaxRank> st{};
  int64_t stride = 1;
  for (int i = s.rank() - 1; i >= 0; --i) {
    st[i] = stride;
    stride *= s[i];
  }
  return st;
}
}  // namespace

Tensor sum_to(const Tensor& g, const Shape& shape) {
  if (g.shape() == shape) return g;
  return dispatch_floating(g.dtype(), "sum_to", [&](auto zero) {
    using T = decltype(zero);
    Tensor out = Tensor::zeros(shape, g.dtype());
    const Shape& gs = g.shape();
    const T* pg = g.data<T>();
    T* po = out.data<T>();
    const int r = gs.rank();
    if (r == 0) return out;  // target is a scalar too
    const auto so = broadcast_strides(shape, gs);
    const int64_t inner = gs[r - 1], rows = gs.numel() / inner;
    const int64_t step = so[r - 1];
    // Serial over rows: each output element sums its inputs in a fixed order.
    for (int64_t row = 0; row < rows; ++row) {
      int64_t rem = row, off = 0;
      for (int d = r - 2; d >= 0; --d) {
        off += (rem % gs[d]) * so[d];
        rem /= gs[d];
      }
      const T* src = pg + row * inner;
      T* dst = po + off;
      if (step == 0) {
        T s = 0;
        for (int64_t i = 0; i < inner; ++i) s += src[i];
        dst[0] += s;
      } else {
        for (int64_t i = 0; i < inner; ++i) dst[i] += src[i];
      }
    }
    return out;
  });
}

void add_inplace(Tensor& acc, const Tensor& g) { axpy_inplace(acc, 1.0, g); }

void axpy_inplace(Tensor& acc, double alpha, const Tensor& g) {
  GEOGRAD_CHECK_SHAPE(acc.shape() == g.shape() && acc.dtype() == g.dtype(), "accumulate: ",
                      g.shape().str(), " into ", acc.shape().str());
  dispatch_floating(acc.dtype(), "accumulate", [&](auto zero) {
    using T = decltype(zero);
    T* a = acc.data<T>();
    const T* b = g.data<T>();
    const T s = static_cast<T>(alpha);
    parallel_for(acc.numel(), kElementwiseGrain, [&](int64_t i0, int64_t i1) {
      for (int64_t i = i0; i < i1; ++i) a[i] += s * b[i];
    });
  });
}

namespace {
// One serial Eigen GEMM (Eigen never threads here: set_num_threads keeps it at 1).
template <class T>
void gemm_serial(bool trans_a, bool trans_b, int64_t m, int64_t n, int64_t k, T alpha, const T* a, int64_t lda,
                 const T* b, int64_t ldb, T beta, T* c, int64_t ldc) {
  using Mat = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  using Stride = Eigen::OuterStride<>;
  using ConstMap = Eigen::Map<const Mat, 0, Stride>;
  Eigen::Map<Mat, 0, Stride> C(c, m, n, Stride(ldc));
  if (m == 0 || n == 0) return;
  if constexpr (std::is_same_v<T, float>) {
    if (use_bf16_gemm(m, n, k)) return gemm_bf16(trans_a, trans_b, m, n, k, alpha, a, lda, b, ldb, beta, c, ldc);
  }
  if (k == 0) {
    if (beta == T(0)) C.setZero(); else C *= beta;
    return;
  }
  ConstMap A(a, trans_a ? k : m, trans_a ? m : k, Stride(lda));
  ConstMap B(b, trans_b ? n : k, trans_b ? k : n, Stride(ldb));
  if (trans_a && !trans_b && m > n) {
    // A^T B with m > n (weight gradients dZ^T X): Eigen packs far less when the
    // result is column-major (measured for 1024 x 128 x 32768: 135 -> 83 ms), so
    // compute it into a small column-major buffer and copy.
    Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic> t(m, n);
    t.noalias() = alpha * A.transpose() * B;
    if (beta == T(0)) C = t; else C = beta * C + t;
    return;
  }
  auto run = [&](const auto& opA, const auto& opB) {
    if (beta == T(0)) {
      C.noalias() = alpha * opA * opB;
    } else {
      if (beta != T(1)) C *= beta;
      C.noalias() += alpha * opA * opB;
    }
  };
  if (!trans_a && !trans_b) run(A, B);
  else if (trans_a && !trans_b) run(A.transpose(), B);
  else if (!trans_a && trans_b) run(A, B.transpose());
  else run(A.transpose(), B.transpose());
}

// Multiply-adds below which a GEMM runs on the calling thread alone.
constexpr double kParallelGemmWork = 1 << 21;
}  // namespace

// Threads split the GEMM themselves, deterministically for a given thread count:
// rows or columns of C (whichever side is longer) in contiguous slabs, each a
// serial Eigen GEMM. Eigen's own OpenMP split is not used: its barriers collapse
// when the machine is busy (measured: 8.8 ms serial vs 572 ms on 2 threads for a
// 64 x 320 x 12000 product under load). A product with a small C and a long inner
// dimension splits the inner dimension instead and adds the partial results in
// thread order.
template <class T>
void gemm(bool trans_a, bool trans_b, int64_t m, int64_t n, int64_t k, T alpha, const T* a, int64_t lda,
          const T* b, int64_t ldb, T beta, T* c, int64_t ldc) {
  const int threads = num_threads();
  const double work = static_cast<double>(m) * n * k;
  if (threads <= 1 || work < kParallelGemmWork || omp_in_parallel_region()) {
    gemm_serial(trans_a, trans_b, m, n, k, alpha, a, lda, b, ldb, beta, c, ldc);
    return;
  }
  // Element (i, j) of op(A) / op(B) as pointers into the stored matrices.
  auto a_at = [&](int64_t i, int64_t p) { return trans_a ? a + p * lda + i : a + i * lda + p; };
  auto b_at = [&](int64_t p, int64_t j) { return trans_b ? b + j * ldb + p : b + p * ldb + j; };
  const int64_t slab_rows = 16, slab_cols = 64;
  // Every slab packs all of the operand it does not split, so split the longer
  // side of C: rows when m >= n, columns otherwise (measured for 256 x 1024 x 1024:
  // 267-270 GFLOP/s with columns, 250-254 with rows; 1024 x 1024 x 256: rows 264,
  // columns 237-248).
  const bool rows_fit = m >= threads * slab_rows, cols_fit = n >= threads * slab_cols;
  if (rows_fit && (m >= n || !cols_fit)) {
    parallel_for(m, slab_rows, [&](int64_t r0, int64_t r1) {
      gemm_serial(trans_a, trans_b, r1 - r0, n, k, alpha, a_at(r0, 0), lda, b, ldb, beta, c + r0 * ldc, ldc);
    });
  } else if (cols_fit) {
    parallel_for(n, slab_cols, [&](int64_t c0, int64_t c1) {
      gemm_serial(trans_a, trans_b, m, c1 - c0, k, alpha, a, lda, b_at(0, c0), ldb, beta, c + c0, ldc);
    });
  } else {
    // Split k: thread t computes its share into a private buffer, then the
    // partials are added in thread order.
    std::vector<std::vector<T>> part(threads, std::vector<T>(static_cast<size_t>(m * n)));
    parallel_for(threads, 1, [&](int64_t t0, int64_t t1) {
      for (int64_t t = t0; t < t1; ++t) {
        const int64_t p0 = k * t / threads, p1 = k * (t + 1) / threads;
        gemm_serial(trans_a, trans_b, m, n, p1 - p0, alpha, a_at(0, p0), lda, b_at(p0, 0), ldb, T(0),
                    part[t].data(), n);
      }
    });
    for (int64_t i = 0; i < m; ++i) {
      T* ci = c + i * ldc;
      for (int64_t j = 0; j < n; ++j) {
        T acc = beta == T(0) ? T(0) : beta * ci[j];
        for (int t = 0; t < threads; ++t) acc += part[t][i * n + j];
        ci[j] = acc;
      }
    }
  }
}

template void gemm<float>(bool, bool, int64_t, int64_t, int64_t, float, const float*, int64_t, const float*,
                          int64_t, float, float*, int64_t);
template void gemm<double>(bool, bool, int64_t, int64_t, int64_t, double, const double*, int64_t,
                           const double*, int64_t, double, double*, int64_t);

template <class T>
SharedB<T>::SharedB(bool trans_b, int64_t k, int64_t n, const T* b, int64_t ldb, int64_t typical_m)
    : trans_b_(trans_b), k_(k), n_(n), ldb_(ldb), b_(b) {
  if constexpr (std::is_same_v<T, float>) {
    if (use_bf16_gemm(typical_m, n, k)) packed_ = std::make_unique<const Bf16PackedB>(trans_b, k, n, b, ldb);
  }
}

template <class T>
void SharedB<T>::gemm(bool trans_a, int64_t m, T alpha, const T* a, int64_t lda, T beta, T* c, int64_t ldc) const {
  if (!omp_in_parallel_region() && num_threads() > 1) {
    kernels::gemm<T>(trans_a, trans_b_, m, n_, k_, alpha, a, lda, b_, ldb_, beta, c, ldc);
    return;
  }
  if constexpr (std::is_same_v<T, float>) {
    if (packed_ && use_bf16_gemm(m, n_, k_)) return gemm_bf16(trans_a, m, alpha, a, lda, *packed_, beta, c, ldc);
  }
  gemm_serial(trans_a, trans_b_, m, n_, k_, alpha, a, lda, b_, ldb_, beta, c, ldc);
}

template class SharedB<float>;
template class SharedB<double>;

Tensor permute_copy(const Tensor& x, const std::vector<int>& perm) {
  const Shape& xs = x.shape();
  const int r = xs.rank();
  GEOGRAD_CHECK_SHAPE(static_cast<int>(perm.size()) == r, "permute: ", perm.size(),
                      " dims given for a tensor of shape ", xs.str());
  std::vector<int64_t> od(r);
  std::vector<bool> seen(r, false);
  for (int i = 0; i < r; ++i) {
    const int p = xs.wrap_dim(perm[i]);
    GEOGRAD_CHECK_SHAPE(!seen[p], "permute: dimension ", p, " repeated");
    seen[p] = true;
    od[i] = xs[p];
  }
  const Shape os(od);
  Tensor out = Tensor::empty(os, x.dtype());
  const auto xst = contiguous_strides(xs);
  std::array<int64_t, Shape::kMaxRank> src_stride{};  // stride in x of each output dim
  for (int i = 0; i < r; ++i) src_stride[i] = xst[xs.wrap_dim(perm[i])];
  const size_t esize = dtype_size(x.dtype());
  const char* src = static_cast<const char*>(x.raw_data());
  char* dst = static_cast<char*>(out.raw_data());
  const int64_t n = os.numel();
  if (n == 0) return out;
  const int64_t inner = r ? os[r - 1] : 1, rows = n / inner;
  const int64_t inner_stride = r ? src_stride[r - 1] : 0;
  auto copy_rows = [&](auto elem) {
    using E = decltype(elem);
    const E* s = reinterpret_cast<const E*>(src);
    E* d = reinterpret_cast<E*>(dst);
    parallel_for(rows, std::max<int64_t>(1, kElementwiseGrain / inner), [&](int64_t r0, int64_t r1) {
      for (int64_t row = r0; row < r1; ++row) {
        int64_t rem = row, off = 0;
        for (int dd = r - 2; dd >= 0; --dd) {
          off += (rem % os[dd]) * src_stride[dd];
          rem /= os[dd];
        }
        E* o = d + row * inner;
        for (int64_t i = 0; i < inner; ++i) o[i] = s[off + i * inner_stride];
      }
    });
  };
  if (esize == 4) copy_rows(int32_t{}); else copy_rows(int64_t{});
  return out;
}

}  // namespace geograd::kernels
