#pragma once
// Helpers of the index ops (index.cpp, neighbor_linear.cpp) and of the point ops
// built the same way (points/: edge_conv, interpolate): index validation, the CSR
// reverse index, and the two row kernels every gather/scatter pair is made of. A
// tensor is viewed as (outer, rows, inner): rows are the indexed dim, inner the
// contiguous run of elements copied or summed per row. Not a user API (detail).
#include <cstdint>
#include <string>
#include <vector>

#include "geograd/tensor/tensor.h"

namespace geograd::ops::detail {

// Throws ShapeError unless idx is int32 and every entry is in [0, bound), or is -1
// when allow_minus_one. `what` names the op and the index argument.
void check_indices(const Tensor& idx, int64_t bound, const std::string& what, bool allow_minus_one = false);

// CSR reverse index of an index list: the positions i with idx[i] == t, for each
// target t in [0, targets), ascending (a stable counting sort); negative entries
// are skipped. Walking it per target gives every segment reduction a fixed
// summation order on one thread, so results do not depend on the thread count.
struct ReverseIndex {
  std::vector<int64_t> offsets;    // targets + 1
  std::vector<int64_t> positions;  // positions of target t: [offsets[t], offsets[t + 1])
  static ReverseIndex build(const int32_t* idx, int64_t n, int64_t targets) {
    return build_keyed(n, targets, [idx](int64_t i) { return static_cast<int64_t>(idx[i]); });
  }
  // The same with target key(i) for position i in [0, n) (negative: skipped).
  template <class Key>
  static ReverseIndex build_keyed(int64_t n, int64_t targets, const Key& key);
  int64_t count(int64_t t) const { return offsets[t + 1] - offsets[t]; }
};

template <class Key>
ReverseIndex ReverseIndex::build_keyed(int64_t n, int64_t targets, const Key& key) {
  ReverseIndex r;
  r.offsets.assign(targets + 1, 0);
  for (int64_t i = 0; i < n; ++i)
    if (const int64_t t = key(i); t >= 0) ++r.offsets[t + 1];
  for (int64_t t = 0; t < targets; ++t) r.offsets[t + 1] += r.offsets[t];
  r.positions.resize(r.offsets[targets]);
  std::vector<int64_t> cursor(r.offsets.begin(), r.offsets.end() - 1);
  for (int64_t i = 0; i < n; ++i)
    if (const int64_t t = key(i); t >= 0) r.positions[cursor[t]++] = i;
  return r;
}

// out (outer, L, inner)[o, l, :] = src (outer, D, inner)[o, idx[l], :], any dtype.
void gather_rows(const Tensor& src, const int32_t* idx, int64_t outer, int64_t rows_src, int64_t L,
                 int64_t inner, Tensor& out);

// out (outer, D, inner)[o, d, :] = sum of src (outer, L, inner)[o, l, :] over the
// positions l of target d in rev (ascending l); 0 for an empty target. Floats only.
void segment_sum_rows(const Tensor& src, const ReverseIndex& rev, int64_t outer, int64_t L, int64_t D,
                      int64_t inner, Tensor& out);

}  // namespace geograd::ops::detail
