#include "geograd/spectral/sparse_product.h"

#include <algorithm>

#include "geograd/core/error.h"
#include "geograd/core/parallel.h"

namespace geograd {
namespace spectral {

CsrMatrix csr_of(const SparseMatrix& m) {
  Eigen::SparseMatrix<double, Eigen::RowMajor> r = m;  // sorted columns within each row
  r.makeCompressed();
  CsrMatrix out;
  out.rows = r.rows(), out.cols = r.cols();
  out.offsets.assign(r.outerIndexPtr(), r.outerIndexPtr() + r.rows() + 1);
  out.columns.assign(r.innerIndexPtr(), r.innerIndexPtr() + r.nonZeros());
  out.values.assign(r.valuePtr(), r.valuePtr() + r.nonZeros());
  return out;
}

CsrMatrix transposed(const CsrMatrix& m) {
  CsrMatrix t;
  t.rows = m.cols, t.cols = m.rows;
  t.offsets.assign(t.rows + 1, 0);
  for (int32_t c : m.columns) ++t.offsets[c + 1];
  for (int64_t i = 0; i < t.rows; ++i) t.offsets[i + 1] += t.offsets[i];
  t.columns.resize(m.columns.size());
  t.values.resize(m.values.size());
  std::vector<int32_t> next(t.offsets.begin(), t.offsets.end() - 1);
  for (int64_t i = 0; i < m.rows; ++i)  // rows ascending, so each transposed row comes out sorted
    for (int32_t p = m.offsets[i]; p < m.offsets[i + 1]; ++p) {
      const int32_t q = next[m.columns[p]]++;
      t.columns[q] = static_cast<int32_t>(i), t.values[q] = m.values[p];
    }
  return t;
}

std::shared_ptr<const SparseOperator> sparse_operator(const SparseMatrix& m) {
  auto op = std::make_shared<SparseOperator>();
  op->matrix = csr_of(m);
  op->transpose = transposed(op->matrix);
  return op;
}

namespace {

Tensor multiply(const CsrMatrix& a, const Tensor& x, const char* what) {
  GEOGRAD_CHECK_SHAPE(x.defined() && x.dim() == 2 && x.size(0) == a.cols, "sparse_product: ", what, " must be (",
                      a.cols, ", C), got ", x.defined() ? x.shape().str() : "undefined");
  const int64_t C = x.size(1);
  Tensor out = Tensor::empty(Shape{a.rows, C}, x.dtype());
  dispatch_floating(x.dtype(), "sparse_product", [&](auto zero) {
    using T = decltype(zero);
    const T* px = x.data<T>();
    T* po = out.data<T>();
    parallel_for(a.rows, std::max<int64_t>(1, 4096 / std::max<int64_t>(C, 1)), [&](int64_t r0, int64_t r1) {
      for (int64_t i = r0; i < r1; ++i) {
        T* o = po + i * C;
        std::fill(o, o + C, T(0));
        for (int32_t p = a.offsets[i]; p < a.offsets[i + 1]; ++p) {
          const T w = static_cast<T>(a.values[p]);
          const T* src = px + static_cast<int64_t>(a.columns[p]) * C;
          for (int64_t c = 0; c < C; ++c) o[c] += w * src[c];
        }
      }
    });
  });
  return out;
}

}  // namespace
}  // namespace spectral

namespace ops {

Tensor SparseProduct::forward(const Tensor& x) {
  GEOGRAD_CHECK(op != nullptr, "sparse_product: no matrix");
  return spectral::multiply(op->matrix, x, "x");
}

std::vector<Tensor> SparseProduct::backward(const Tensor& g, Needs n) {
  if (!n[0]) return {Tensor()};
  return {spectral::multiply(op->transpose, g, "the gradient")};
}

}  // namespace ops
}  // namespace geograd
