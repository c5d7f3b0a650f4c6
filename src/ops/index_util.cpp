#include "geograd/ops/index_util.h"

#include <algorithm>
#include <cstring>

#include "geograd/core/parallel.h"

namespace geograd::ops::detail {

void check_indices(const Tensor& idx, int64_t bound, const std::string& what, bool allow_minus_one) {
  GEOGRAD_CHECK_SHAPE(idx.defined(), what, ": index tensor is undefined");
  GEOGRAD_CHECK_SHAPE(idx.dtype() == DType::I32, what, ": indices must be int32, got ", dtype_name(idx.dtype()),
                      " of shape ", idx.shape().str());
  const int32_t* p = idx.data<int32_t>();
  const int64_t lo = allow_minus_one ? -1 : 0;
  for (int64_t i = 0; i < idx.numel(); ++i)
    GEOGRAD_CHECK_SHAPE(p[i] >= lo && p[i] < bound, what, ": index ", p[i], " at flat position ", i, " of ",
                        idx.shape().str(), " is out of range [", lo, ", ", bound, ")");
}

void gather_rows(const Tensor& src, const int32_t* idx, int64_t outer, int64_t rows_src, int64_t L,
                 int64_t inner, Tensor& out) {
  const size_t row_bytes = static_cast<size_t>(inner) * dtype_size(src.dtype());
  const char* s = static_cast<const char*>(src.raw_data());
  char* o = static_cast<char*>(out.raw_data());
  const int64_t grain = std::max<int64_t>(1, (1 << 16) / std::max<size_t>(row_bytes, 1));
  parallel_for(outer * L, grain, [&](int64_t r0, int64_t r1) {
    for (int64_t r = r0; r < r1; ++r) {
      const int64_t oi = r / L, l = r % L;
      std::memcpy(o + r * row_bytes, s + (oi * rows_src + idx[l]) * row_bytes, row_bytes);
    }
  });
}

void segment_sum_rows(const Tensor& src, const ReverseIndex& rev, int64_t outer, int64_t L, int64_t D,
                      int64_t inner, Tensor& out) {
  dispatch_floating(src.dtype(), "segment_sum", [&](auto zero) {
    using T = decltype(zero);
    const T* s = src.data<T>();
    T* o = out.data<T>();
    const int64_t per_row = std::max<int64_t>(1, inner * std::max<int64_t>(1, L / std::max<int64_t>(D, 1)));
    parallel_for(outer * D, std::max<int64_t>(1, (1 << 15) / per_row), [&](int64_t r0, int64_t r1) {
      for (int64_t r = r0; r < r1; ++r) {
        const int64_t oi = r / D, d = r % D;
        T* dst = o + r * inner;
        std::fill(dst, dst + inner, T(0));
        for (int64_t j = rev.offsets[d]; j < rev.offsets[d + 1]; ++j) {
          const T* row = s + (oi * L + rev.positions[j]) * inner;
          for (int64_t i = 0; i < inner; ++i) dst[i] += row[i];
        }
      }
    });
  });
}

}  // namespace geograd::ops::detail
