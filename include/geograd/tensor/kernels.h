#pragma once
// Raw kernels on tensors: no graph, no autograd. Ops in geograd/ops/ build their
// forward and backward passes from these.
#include <cmath>
#include <cstdint>
#include <memory>

#include "geograd/core/parallel.h"
#include "geograd/tensor/gemm_bf16.h"
#include "geograd/tensor/tensor.h"

namespace geograd::kernels {

constexpr int64_t kElementwiseGrain = 1 << 15;

// y[i] = f(x[i]) for float tensors of any shape.
template <class T, class F>
void map(const T* x, T* y, int64_t n, const F& f) {
  parallel_for(n, kElementwiseGrain, [&](int64_t b, int64_t e) {
    for (int64_t i = b; i < e; ++i) y[i] = f(x[i]);
  });
}

// Strides (in elements) of `in` as seen from the broadcast output shape `out`:
// 0 where `in` has size 1 or is missing.
inline std::array<int64_t, Shape::kMaxRank> broadcast_strides(const Shape& in, const Shape& out) {
  std::array<int64_t, Shape::kMaxRank> s{};
  int64_t stride = 1;
  for (int i = out.rank() - 1, j = in.rank() - 1; i >= 0; --i, --j) {
    if (j >= 0 && in[j] != 1) {
      s[i] = stride;
      stride *= in[j];
    } else {
      if (j >= 0) stride *= in[j];
      s[i] = 0;
    }
  }
  return s;
}

// out[i] = f(a[ia(i)], b[ib(i)]) with NumPy broadcasting; `out` already has the
// broadcast shape. Walks rows of the last dim so the inner loop is a plain strided loop.
template <class T, class F>
void broadcast_binary(const Tensor& a, const Tensor& b, Tensor& out, const F& f) {
  const Shape& os = out.shape();
  const T* pa = a.data<T>();
  const T* pb = b.data<T>();
  T* po = out.data<T>();
  const int64_t n = os.numel();
  if (n == 0) return;
  if (a.shape() == os && b.shape() == os) {
    parallel_for(n, kElementwiseGrain, [&](int64_t s, int64_t e) {
      for (int64_t i = s; i < e; ++i) po[i] = f(pa[i], pb[i]);
    });
    return;
  }
  const int r = os.rank();
  if (r == 0) {
    po[0] = f(pa[0], pb[0]);
    return;
  }
  const auto sa = broadcast_strides(a.shape(), os), sb = broadcast_strides(b.shape(), os);
  const int64_t inner = os[r - 1], rows = n / inner;
  const int64_t ia_step = sa[r - 1], ib_step = sb[r - 1];
  parallel_for(rows, std::max<int64_t>(1, kElementwiseGrain / inner), [&](int64_t r0, int64_t r1) {
    for (int64_t row = r0; row < r1; ++row) {
      int64_t rem = row, oa = 0, ob = 0;
      for (int d = r - 2; d >= 0; --d) {
        const int64_t idx = rem % os[d];
        rem /= os[d];
        oa += idx * sa[d];
        ob += idx * sb[d];
      }
      T* o = po + row * inner;
      for (int64_t i = 0; i < inner; ++i) o[i] = f(pa[oa + i * ia_step], pb[ob + i * ib_step]);
    }
  });
}

// Sums g (broadcast shape) down to `shape` (the reverse of broadcasting).
Tensor sum_to(const Tensor& g, const Shape& shape);

// acc += g (same shape and dtype).
void add_inplace(Tensor& acc, const Tensor& g);
// acc += alpha * g
void axpy_inplace(Tensor& acc, double alpha, const Tensor& g);

// Row-major GEMM through Eigen: C = alpha * op(A) * op(B) + beta * C, with
// op(A) M x K, op(B) K x N; lda/ldb/ldc are row strides of the stored matrices.
template <class T>
void gemm(bool trans_a, bool trans_b, int64_t m, int64_t n, int64_t k, T alpha, const T* a, int64_t lda,
          const T* b, int64_t ldb, T beta, T* c, int64_t ldc);
extern template void gemm<float>(bool, bool, int64_t, int64_t, int64_t, float, const float*, int64_t,
                                 const float*, int64_t, float, float*, int64_t);
extern template void gemm<double>(bool, bool, int64_t, int64_t, int64_t, double, const double*, int64_t,
                                  const double*, int64_t, double, double*, int64_t);

// op(B) shared by many products with different A (a layer's weight, used by every
// block of rows). In bf16 matmul precision it is rounded and laid out in AMX tiles
// once (Bf16PackedB) instead of once per product; the results are those of gemm.
// b must outlive this object and not change while it is used.
template <class T>
class SharedB {
 public:
  // typical_m: the rows of the products to come (whether bf16 pays off).
  SharedB(bool trans_b, int64_t k, int64_t n, const T* b, int64_t ldb, int64_t typical_m);
  // C = alpha * op(A) * op(B) + beta * C with op(A) m x k, as gemm (serial inside
  // a parallel region; outside one gemm may split it across threads, repacking B).
  void gemm(bool trans_a, int64_t m, T alpha, const T* a, int64_t lda, T beta, T* c, int64_t ldc) const;

 private:
  bool trans_b_;
  int64_t k_, n_, ldb_;
  const T* b_;
  std::unique_ptr<const Bf16PackedB> packed_;  // float in bf16 precision only
};
extern template class SharedB<float>;
extern template class SharedB<double>;

// Copy of x with its dims reordered: out.shape[i] = x.shape[perm[i]].
Tensor permute_copy(const Tensor& x, const std::vector<int>& perm);

}  // namespace geograd::kernels
