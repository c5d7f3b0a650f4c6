// EdgeConv composites: the fused layer (two per-point linears + EdgeConvMax) and
// the reference's unfused edge features.
#include "geograd/points/edge_conv.h"

#include "geograd/ops/elementwise.h"
#include "geograd/ops/index.h"
#include "geograd/ops/index_util.h"
#include "geograd/ops/linalg.h"
#include "geograd/ops/shape.h"

namespace geograd::points {

namespace {
std::string str(const Tensor& t) { return t.defined() ? t.shape().str() : "undefined"; }

void check_x_idx(const Tensor& x, const Tensor& idx, const char* op) {
  GEOGRAD_CHECK_SHAPE(x.defined() && x.dim() == 3, op, ": x must be (B, N, C), got ", str(x));
  GEOGRAD_CHECK_SHAPE(idx.defined() && idx.dim() == 3 && idx.size(0) == x.size(0) && idx.size(1) == x.size(1),
                      op, ": idx must be (B, N, k) = (", x.size(0), ", ", x.size(1), ", k) for x ", x.shape().str(),
                      ", got ", str(idx));
}
}  // namespace

Tensor edge_conv(const Tensor& x, const Tensor& idx, const Tensor& weight, const Tensor& gamma, const Tensor& beta,
                 const Tensor& running_mean, const Tensor& running_var, const EdgeConvOptions& options) {
  check_x_idx(x, idx, "edge_conv");
  const int64_t C = x.size(2);
  GEOGRAD_CHECK_SHAPE(weight.defined() && weight.dim() == 2 && weight.size(1) == 2 * C, "edge_conv: weight ",
                      str(weight), " must be (C', 2C = ", 2 * C, ") for x ", x.shape().str());
  const Tensor w1 = slice(weight, 1, 0, C), w2 = slice(weight, 1, C, 2 * C);
  ops::EdgeConvMax op;
  op.training = options.training || !running_mean.defined();  // torch: no running stats -> batch stats
  op.eps = options.eps, op.momentum = options.momentum, op.slope = options.slope;
  op.running_mean = running_mean, op.running_var = running_var;
  return record(op, linear(x, w1), linear(x, w2 - w1), idx, gamma, beta);
}

double count_batch(nn::BatchNorm& bn) {
  if (!bn.is_training() || !bn.options.track_running_stats) return 0.0;
  const int64_t seen = ++bn.num_batches_tracked.data<int64_t>()[0];
  return bn.options.momentum ? *bn.options.momentum : 1.0 / static_cast<double>(seen);
}

Tensor edge_conv(const Tensor& x, const Tensor& idx, const Tensor& weight, nn::BatchNorm& bn, double slope) {
  GEOGRAD_CHECK(bn.options.affine, "edge_conv: the BatchNorm must be affine (DGCNN's is)");
  EdgeConvOptions o;
  o.training = bn.is_training();
  o.eps = bn.options.eps;
  o.slope = slope;
  const bool track = bn.options.track_running_stats;
  o.momentum = count_batch(bn);
  return edge_conv(x, idx, weight, bn.weight, bn.bias, track ? bn.running_mean : Tensor(),
                   track ? bn.running_var : Tensor(), o);
}

namespace {
// Flat row ids b * N + idx[b, i, k] into x viewed as (B * N, C), checked.
Tensor flat_rows(const Tensor& x, const Tensor& idx, const char* op) {
  check_x_idx(x, idx, op);
  const int64_t N = x.size(1), K = idx.size(2), total = idx.numel();
  ops::detail::check_indices(idx, N, std::string(op) + " (idx: neighbours among the " + std::to_string(N) + " points)");
  std::vector<int32_t> rows(total);
  const int32_t* pi = idx.data<int32_t>();
  for (int64_t e = 0; e < total; ++e) rows[e] = static_cast<int32_t>(e / (N * K) * N + pi[e]);
  return Tensor::from_vector(rows, Shape{total});
}

Tensor gather_rows(const Tensor& x, const Tensor& rows, int64_t K) {
  const int64_t B = x.size(0), N = x.size(1), C = x.size(2);
  return reshape(index_select(reshape(x, {B * N, C}), 0, rows), {B, N, K, C});
}
}  // namespace

Tensor gather_neighbours(const Tensor& x, const Tensor& idx) {
  return gather_rows(x, flat_rows(x, idx, "gather_neighbours"), idx.size(2));
}

Tensor neighbour_offsets_and_centres(const Tensor& x, const Tensor& idx) {
  const Tensor rows = flat_rows(x, idx, "neighbour_offsets_and_centres");
  const int64_t K = idx.size(2);
  std::vector<int32_t> self(rows.numel());
  for (int64_t e = 0; e < rows.numel(); ++e) self[e] = static_cast<int32_t>(e / K);
  const Tensor xj = gather_rows(x, rows, K), xi = gather_rows(x, Tensor::from_vector(self, rows.shape()), K);
  return concat({xj - xi, xi}, 3);
}

}  // namespace geograd::points
