#include "geograd/models/pointnet/blocks.h"

#include <algorithm>

#include "geograd/autograd/grad_mode.h"
#include "geograd/core/parallel.h"
#include "geograd/nn/linear.h"
#include "geograd/nn/norm.h"
#include "geograd/ops/fused_linear_norm.h"
#include "geograd/ops/index.h"
#include "geograd/ops/reduce.h"
#include "geograd/ops/shape.h"

namespace geograd::models::pointnet {

namespace {
nn::MLPOptions bn_relu_options() {
  nn::MLPOptions o;
  o.norm = [](int64_t width) { return std::make_shared<nn::BatchNorm>(width); };
  return o;
}
}  // namespace

std::vector<int64_t> with_input(int64_t in, const std::vector<int64_t>& widths) {
  std::vector<int64_t> all{in};
  all.insert(all.end(), widths.begin(), widths.end());
  return all;
}

std::shared_ptr<nn::MLP> shared_mlp(const std::vector<int64_t>& widths, double dropout) {
  nn::MLPOptions o = bn_relu_options();
  o.activate_last = true;
  o.dropout = dropout;
  return std::make_shared<nn::MLP>(widths, o);
}

std::shared_ptr<nn::MLP> fc_head(const std::vector<int64_t>& widths, double dropout) {
  nn::MLPOptions o = bn_relu_options();
  o.dropout = dropout;
  return std::make_shared<nn::MLP>(widths, o);
}

namespace {
// The BatchNorm's momentum for this call, counting the batch as BatchNorm::forward does.
double next_momentum(nn::BatchNorm& bn) {
  if (!bn.is_training()) return 0;
  const int64_t seen = ++bn.num_batches_tracked.data<int64_t>()[0];
  return bn.options.momentum ? *bn.options.momentum : 1.0 / static_cast<double>(seen);
}

bool is_relu(const std::shared_ptr<nn::Layer>& l) {
  auto a = std::dynamic_pointer_cast<nn::Activation>(l);
  return a && a->spec.kind == nn::ActivationKind::Relu;
}
}  // namespace

Tensor run_mlp(const nn::MLP& mlp, const Tensor& x, size_t begin, bool max_over_points) {
  Tensor h = x;
  bool reduced = false;
  // Entered after a Linear: x is its product without the bias, which is added next.
  const auto entered_after = begin > 0 ? std::dynamic_pointer_cast<nn::Linear>(mlp[begin - 1]) : nullptr;
  Tensor pending_bias = entered_after ? entered_after->bias : Tensor();
  for (size_t i = begin; i < mlp.size();) {
    auto lin = std::dynamic_pointer_cast<nn::Linear>(mlp[i]);
    const size_t bn_at = lin ? i + 1 : i;
    auto bn = bn_at < mlp.size() ? std::dynamic_pointer_cast<nn::BatchNorm>(mlp[bn_at]) : nullptr;
    const bool fused = bn && bn->options.track_running_stats && bn_at + 1 < mlp.size() && is_relu(mlp[bn_at + 1]);
    const bool norm_takes_pending = fused && !lin;
    if (pending_bias.defined() && !norm_takes_pending) h = h + pending_bias;
    const Tensor bias = lin ? lin->bias : norm_takes_pending ? pending_bias : Tensor();
    pending_bias = Tensor();
    if (fused) {
      LinearNormOptions o;
      o.training = bn->is_training();
      o.momentum = next_momentum(*bn);
      o.eps = bn->options.eps;
      i = bn_at + 2;
      o.max_over_points = reduced = max_over_points && i == mlp.size();  // the last layer takes the max itself
      h = linear_norm_act(h, lin ? lin->weight : Tensor(), bias, bn->weight, bn->bias, bn->running_mean,
                          bn->running_var, o);
    } else {
      h = mlp[i]->forward(h);
      ++i;
    }
  }
  return max_over_points && !reduced ? max(h, {static_cast<int>(h.dim()) - 2}) : h;
}

Tensor mlp_max_over_points(const nn::MLP& mlp, const Tensor& x) {
  GEOGRAD_CHECK_SHAPE(x.dim() == 3, "mlp_max_over_points: points must be (B, N, C), got ", x.shape().str());
  // About kChunkRows rows per chunk (a (2048, 1024) float activation is 8 MB).
  constexpr int64_t kChunkRows = 2048;
  const int64_t B = x.size(0), per = std::max<int64_t>(1, kChunkRows / std::max<int64_t>(1, x.size(1)));
  if (mlp.is_training() || grad_enabled() || B <= per) return run_mlp(mlp, x, 0, true);
  const int64_t chunks = (B + per - 1) / per;
  auto run = [&](int64_t c) { return run_mlp(mlp, slice(x, 0, c * per, std::min(B, (c + 1) * per)), 0, true); };
  std::vector<Tensor> parts(static_cast<size_t>(chunks));
  parts[0] = run(0);  // on this thread first, so a bad input throws here and not inside a parallel region
  // Threads take whole chunks: one parallel region instead of several per chunk
  // (whose barriers cost a time slice each when the machine is busy).
  parallel_for(chunks - 1, 1, [&](int64_t c0, int64_t c1) {
    const NoGradGuard guard;  // grad mode is per thread
    for (int64_t c = c0 + 1; c < c1 + 1; ++c) parts[static_cast<size_t>(c)] = run(c);
  });
  return concat(parts, 0);
}

Tensor gather_points(const Tensor& x, const Tensor& idx, const char* who) {
  GEOGRAD_CHECK_SHAPE(x.dim() == 3, who, ": points must be (B, N, C), got ", x.shape().str());
  GEOGRAD_CHECK_SHAPE(idx.dtype() == DType::I32 && idx.dim() >= 2 && idx.size(0) == x.size(0), who,
                      ": index table must be int32 (B, ...) with B = ", x.size(0), ", got ", dtype_name(idx.dtype()),
                      " ", idx.shape().str());
  const int64_t B = x.size(0), N = x.size(1), C = x.size(2), per = idx.numel() / B;
  // One flat index over the (B * N) rows: sample b's entries are offset by b * N.
  Tensor flat = Tensor::empty(Shape{idx.numel()}, DType::I32);
  const int32_t* in = idx.data<int32_t>();
  int32_t* out = flat.data<int32_t>();
  for (int64_t b = 0; b < B; ++b)
    for (int64_t i = 0; i < per; ++i) {
      const int32_t j = in[b * per + i];
      GEOGRAD_CHECK(j >= 0 && j < N, who, ": index ", j, " out of range for ", N, " points");
      out[b * per + i] = static_cast<int32_t>(b * N + j);
    }
  std::vector<int64_t> shape = idx.shape().vec();
  shape.push_back(C);
  return reshape(index_select(reshape(x, {B * N, C}), 0, flat), shape);
}

void check_batch(const pointcloud::PointBatch& batch, const pointcloud::PointModelConfig& config, const char* who) {
  const Tensor& xyz = batch.xyz;
  GEOGRAD_CHECK_SHAPE(xyz.defined() && xyz.dim() == 3 && xyz.size(2) == 3 && xyz.size(1) > 1, who,
                      ": xyz must be (B, N, 3) with N > 1, got ", xyz.defined() ? xyz.shape().str() : "undefined");
  const int64_t B = xyz.size(0), N = xyz.size(1);
  if (config.input_features > 0) {
    GEOGRAD_CHECK_SHAPE(batch.features.defined() && batch.features.shape() == Shape({B, N, config.input_features}),
                        who, ": the config expects features (", B, ", ", N, ", ", config.input_features, "), got ",
                        batch.features.defined() ? batch.features.shape().str() : "none");
  } else {
    GEOGRAD_CHECK_SHAPE(!batch.features.defined(), who, ": the batch has extra features ",
                        batch.features.shape().str(), " but the config has input_features = 0");
  }
  if (config.num_categories > 0) {
    GEOGRAD_CHECK_SHAPE(batch.category.defined() && batch.category.shape() == Shape({B, config.num_categories}), who,
                        ": the config expects a one-hot category (", B, ", ", config.num_categories, "), got ",
                        batch.category.defined() ? batch.category.shape().str() : "none");
  }
}

Tensor append_features(const Tensor& x, const pointcloud::PointBatch& batch) {
  return batch.features.defined() ? concat({x, batch.features}, -1) : x;
}

int scaled_npoint(int ref, int num_points) {
  GEOGRAD_CHECK(num_points > 0, "pointnet: num_points must be positive, got ", num_points);
  return std::clamp(static_cast<int>(static_cast<int64_t>(ref) * num_points / 1024), 1, ref);
}

}  // namespace geograd::models::pointnet
