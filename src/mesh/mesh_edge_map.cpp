// ops::MeshEdgeMap and the EdgeMap transpose. Each output row sums its entries in
// CSR order, so results are the same at every thread count; the backward is the
// forward of the transposed maps (no scatter, no atomics).
#include <algorithm>

#include "geograd/mesh/mesh_pool.h"
#include "geograd/tensor/kernels.h"

namespace geograd::mesh {

EdgeMap EdgeMap::transposed() const {
  EdgeMap t;
  t.input_rows = output_rows();
  t.offset.assign(static_cast<size_t>(input_rows) + 1, 0);
  for (int32_t j : index) ++t.offset[static_cast<size_t>(j) + 1];
  for (int64_t j = 0; j < input_rows; ++j) t.offset[j + 1] += t.offset[j];
  t.index.resize(index.size());
  t.weight.resize(weight.size());
  std::vector<int32_t> fill(t.offset.begin(), t.offset.end() - 1);
  for (int64_t r = 0; r < output_rows(); ++r)
    for (int32_t k = offset[r]; k < offset[r + 1]; ++k) {
      const int32_t slot = fill[index[k]]++;
      t.index[slot] = static_cast<int32_t>(r);
      t.weight[slot] = weight[k];
    }
  return t;
}

}  // namespace geograd::mesh

namespace geograd::ops {
namespace {

void check_maps(const mesh::EdgeMaps& maps, const Tensor& x, int64_t out_rows) {
  GEOGRAD_CHECK_SHAPE(x.dim() == 3 && is_floating(x.dtype()), "mesh_edge_map: x must be a float (B, N, C) tensor, got ",
                      x.shape().str(), " ", dtype_name(x.dtype()));
  GEOGRAD_CHECK_SHAPE(static_cast<int64_t>(maps.size()) == x.size(0), "mesh_edge_map: ", maps.size(),
                      " maps for a batch of ", x.size(0));
  for (size_t b = 0; b < maps.size(); ++b) {
    const mesh::EdgeMap& m = maps[b];
    GEOGRAD_CHECK_SHAPE(m.input_rows <= x.size(1) && m.output_rows() <= out_rows, "mesh_edge_map: map ", b, " is ",
                        m.output_rows(), " x ", m.input_rows, ", which does not fit ", x.size(1), " input rows and ",
                        out_rows, " output rows");
    GEOGRAD_CHECK_SHAPE(m.offset.front() == 0 && m.offset.back() == static_cast<int64_t>(m.index.size()) &&
                            m.index.size() == m.weight.size() && std::is_sorted(m.offset.begin(), m.offset.end()),
                        "mesh_edge_map: map ", b, " is not a valid CSR matrix");
    for (int32_t j : m.index)
      GEOGRAD_CHECK_SHAPE(j >= 0 && j < m.input_rows, "mesh_edge_map: map ", b, " reads row ", j, " of ",
                          m.input_rows);
  }
}

// out (B, out_rows, C) = maps applied to x (B, N, C).
Tensor apply_maps(const mesh::EdgeMaps& maps, const Tensor& x, int64_t out_rows) {
  const int64_t B = x.size(0), N = x.size(1), C = x.size(2);
  Tensor out = Tensor::zeros(Shape{B, out_rows, C}, x.dtype());
  dispatch_floating(x.dtype(), "mesh_edge_map", [&](auto zero) {
    using T = decltype(zero);
    const T* px = x.data<T>();
    T* po = out.data<T>();
    const int64_t grain = std::max<int64_t>(1, (int64_t{1} << 16) / std::max<int64_t>(C, 1));
    parallel_for(B * out_rows, grain, [&](int64_t i0, int64_t i1) {
      for (int64_t i = i0; i < i1; ++i) {
        const int64_t b = i / out_rows, r = i % out_rows;
        const mesh::EdgeMap& m = maps[b];
        if (r >= m.output_rows()) continue;
        T* o = po + i * C;
        for (int32_t k = m.offset[r]; k < m.offset[r + 1]; ++k) {
          const T wk = static_cast<T>(m.weight[k]);
          const T* src = px + (b * N + m.index[k]) * C;
          for (int64_t c = 0; c < C; ++c) o[c] += wk * src[c];
        }
      }
    });
  });
  return out;
}

}  // namespace

Tensor MeshEdgeMap::forward(const Tensor& x) {
  GEOGRAD_CHECK(maps != nullptr, "mesh_edge_map: no maps given");
  check_maps(*maps, x, out_rows);
  in_rows = x.size(1);
  return apply_maps(*maps, x, out_rows);
}

std::vector<Tensor> MeshEdgeMap::backward(const Tensor& g, Needs need) {
  if (!need[0]) return {Tensor()};
  mesh::EdgeMaps t;  // O(nnz) each: not worth a parallel region
  for (const mesh::EdgeMap& m : *maps) t.push_back(m.transposed());
  return {apply_maps(t, g, in_rows)};
}

}  // namespace geograd::ops
