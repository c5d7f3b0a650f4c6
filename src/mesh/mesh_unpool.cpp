#include "geograd/mesh/mesh_unpool.h"

#include <algorithm>

namespace geograd::mesh {

UnpoolResult mesh_unpool(const Tensor& x, const std::vector<std::shared_ptr<const PoolHistory>>& history,
                         int64_t rows) {
  GEOGRAD_CHECK_SHAPE(x.dim() == 3 && is_floating(x.dtype()), "mesh_unpool: x must be a float (B, E, C) tensor, got ",
                      x.shape().str(), " ", dtype_name(x.dtype()));
  const int64_t B = x.size(0);
  GEOGRAD_CHECK_SHAPE(static_cast<int64_t>(history.size()) == B, "mesh_unpool: ", history.size(),
                      " pooling records for features of a batch of ", B);
  for (int64_t b = 0; b < B; ++b) {
    GEOGRAD_CHECK(history[b] != nullptr, "mesh_unpool: no pooling record for batch entry ", b);
    const PoolHistory& h = *history[b];
    GEOGRAD_CHECK_SHAPE(h.edges_after <= x.size(1) && h.edges_before <= rows, "mesh_unpool: mesh '", h.source,
                        "' was pooled from ", h.edges_before, " to ", h.edges_after, " edges, which does not fit x ",
                        x.shape().str(), " unpooled to ", rows, " rows");
  }
  auto maps = std::make_shared<EdgeMaps>();
  for (const auto& h : history) maps->push_back(unpool_map(*h));
  UnpoolResult r;
  r.x = mesh_edge_map(x, std::move(maps), rows);
  r.gemm = Tensor::full(Shape{B, rows, 4}, -1, DType::I32);
  int32_t* g = r.gemm.data<int32_t>();
  for (int64_t b = 0; b < B; ++b)
    std::copy(history[b]->gemm_before.begin(), history[b]->gemm_before.end(), g + b * rows * 4);
  return r;
}

}  // namespace geograd::mesh
