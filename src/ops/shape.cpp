#include "geograd/ops/shape.h"

#include <cstring>
#include <numeric>

namespace geograd {
namespace ops {

namespace {
// Copies, for every outer index, `count` rows of `row_bytes` from src (row stride
// src_stride rows) to dst (row stride dst_stride rows); the layout shared by
// concat and slice when a tensor is viewed as (outer, rows, inner).
void copy_blocks(const char* src, char* dst, int64_t outer, int64_t count, int64_t row_bytes, int64_t src_rows,
                 int64_t src_first, int64_t src_step, int64_t dst_rows, int64_t dst_first) {
  parallel_for(outer, std::max<int64_t>(1, (1 << 16) / std::max<int64_t>(count * row_bytes, 1)),
               [&](int64_t o0, int64_t o1) {
                 for (int64_t o = o0; o < o1; ++o)
                   for (int64_t r = 0; r < count; ++r)
                     std::memcpy(dst + ((o * dst_rows) + dst_first + r) * row_bytes,
                                 src + ((o * src_rows) + src_first + r * src_step) * row_bytes, row_bytes);
               });
}
}  // namespace

Tensor Reshape::forward(const Tensor& x) {
  in_shape = x.shape();
  int infer = -1;
  int64_t known = 1;
  for (size_t i = 0; i < shape.size(); ++i) {
    if (shape[i] == -1) {
      GEOGRAD_CHECK_SHAPE(infer < 0, "reshape: more than one -1 in the target shape");
      infer = static_cast<int>(i);
    } else {
      known *= shape[i];
    }
  }
  std::vector<int64_t> target = shape;
  if (infer >= 0) {
    GEOGRAD_CHECK_SHAPE(known > 0 && x.numel() % known == 0, "reshape: cannot view ", in_shape.str(), " with a -1");
    target[infer] = x.numel() / known;
  }
  return x.view_as_shape(Shape(target));
}

std::vector<Tensor> Permute::backward(const Tensor& g, Needs) {
  std::vector<int> inverse(perm.size());
  for (size_t i = 0; i < perm.size(); ++i) inverse[g.shape().wrap_dim(perm[i])] = static_cast<int>(i);
  return {kernels::permute_copy(g, inverse)};
}

Tensor Concat::forward(const std::vector<Tensor>& xs) {
  GEOGRAD_CHECK_SHAPE(!xs.empty(), "concat: no tensors");
  const Shape& s0 = xs[0].shape();
  const int d = s0.wrap_dim(dim);
  dim = d;
  Shape os = s0;
  os[d] = 0;
  sizes.clear();
  for (const Tensor& x : xs) {
    bool ok = x.dim() == s0.rank() && x.dtype() == xs[0].dtype();
    for (int i = 0; ok && i < s0.rank(); ++i) ok = i == d || x.shape()[i] == s0[i];
    GEOGRAD_CHECK_SHAPE(ok, "concat along dim ", d, ": shape ", x.shape().str(), " ", dtype_name(x.dtype()),
                        " does not match ", s0.str(), " ", dtype_name(xs[0].dtype()));
    sizes.push_back(x.shape()[d]);
    os[d] += x.shape()[d];
  }
  Tensor out = Tensor::empty(os, xs[0].dtype());
  const int64_t outer = os.prod(0, d), row_bytes = os.prod(d + 1, os.rank()) * dtype_size(out.dtype());
  int64_t at = 0;
  for (size_t i = 0; i < xs.size(); ++i) {
    copy_blocks(static_cast<const char*>(xs[i].raw_data()), static_cast<char*>(out.raw_data()), outer, sizes[i],
                row_bytes, sizes[i], 0, 1, os[d], at);
    at += sizes[i];
  }
  return out;
}

std::vector<Tensor> Concat::backward(const Tensor& g, Needs n) {
  std::vector<Tensor> grads(sizes.size());
  int64_t at = 0;
  for (size_t i = 0; i < sizes.size(); ++i) {
    if (n[static_cast<int>(i)]) grads[i] = slice(g, dim, at, at + sizes[i]);
    at += sizes[i];
  }
  return grads;
}

namespace {
struct SliceRange {
  int64_t first, count;
};
SliceRange resolve(int64_t len, int64_t start, int64_t end, int64_t step) {
  GEOGRAD_CHECK_SHAPE(step >= 1, "slice: step must be positive, got ", step);
  if (start < 0) start += len;
  if (end < 0) end += len;
  start = std::clamp<int64_t>(start, 0, len);
  end = std::clamp<int64_t>(end, 0, len);
  return {start, end > start ? (end - start + step - 1) / step : 0};
}
}  // namespace

Tensor Slice::forward(const Tensor& x) {
  in_shape = x.shape();
  dim = in_shape.wrap_dim(dim);
  const SliceRange r = resolve(in_shape[dim], start, end, step);
  Shape os = in_shape;
  os[dim] = r.count;
  Tensor out = Tensor::empty(os, x.dtype());
  const int64_t outer = in_shape.prod(0, dim), row_bytes = in_shape.prod(dim + 1, in_shape.rank()) * dtype_size(x.dtype());
  copy_blocks(static_cast<const char*>(x.raw_data()), static_cast<char*>(out.raw_data()), outer, r.count, row_bytes,
              in_shape[dim], r.first, step, r.count, 0);
  return out;
}

std::vector<Tensor> Slice::backward(const Tensor& g, Needs) {
  const SliceRange r = resolve(in_shape[dim], start, end, step);
  Tensor out = Tensor::zeros(in_shape, g.dtype());
  const int64_t outer = in_shape.prod(0, dim), row_bytes = in_shape.prod(dim + 1, in_shape.rank()) * dtype_size(g.dtype());
  const char* src = static_cast<const char*>(g.raw_data());
  char* dst = static_cast<char*>(out.raw_data());
  parallel_for(outer, 1, [&](int64_t o0, int64_t o1) {
    for (int64_t o = o0; o < o1; ++o)
      for (int64_t i = 0; i < r.count; ++i)
        std::memcpy(dst + (o * in_shape[dim] + r.first + i * step) * row_bytes, src + (o * r.count + i) * row_bytes,
                    row_bytes);
  });
  return {out};
}

}  // namespace ops

Tensor transpose(const Tensor& x, int d0, int d1) {
  std::vector<int> perm(x.dim());
  std::iota(perm.begin(), perm.end(), 0);
  std::swap(perm[x.shape().wrap_dim(d0)], perm[x.shape().wrap_dim(d1)]);
  return permute(x, perm);
}

Tensor unsqueeze(const Tensor& x, int dim) {
  const int d = dim < 0 ? dim + x.dim() + 1 : dim;
  GEOGRAD_CHECK_SHAPE(d >= 0 && d <= x.dim(), "unsqueeze: dimension ", dim, " out of range for ", x.shape().str());
  std::vector<int64_t> s = x.shape().vec();
  s.insert(s.begin() + d, 1);
  return reshape(x, s);
}

Tensor squeeze(const Tensor& x, int dim) {
  const int d = x.shape().wrap_dim(dim);
  GEOGRAD_CHECK_SHAPE(x.shape()[d] == 1, "squeeze: dimension ", dim, " of ", x.shape().str(), " is not 1");
  std::vector<int64_t> s = x.shape().vec();
  s.erase(s.begin() + d);
  return reshape(x, s);
}

Tensor stack(const std::vector<Tensor>& xs, int dim) {
  GEOGRAD_CHECK_SHAPE(!xs.empty(), "stack: no tensors");
  std::vector<Tensor> parts;
  for (const Tensor& x : xs) parts.push_back(unsqueeze(x, dim));
  return concat(parts, dim < 0 ? dim + xs[0].dim() + 1 : dim);
}

}  // namespace geograd
