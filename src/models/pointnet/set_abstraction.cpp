#include "geograd/models/pointnet/set_abstraction.h"

#include "geograd/models/pointnet/blocks.h"
#include "geograd/nn/linear.h"
#include "geograd/ops/elementwise.h"
#include "geograd/ops/linalg.h"
#include "geograd/ops/reduce.h"
#include "geograd/ops/shape.h"
#include "geograd/points/sampling.h"

namespace geograd::models::pointnet {

namespace {

void check_points(const PointSet& p, int64_t in_channels, const char* who) {
  GEOGRAD_CHECK_SHAPE(p.xyz.defined() && p.xyz.dim() == 3 && p.xyz.size(2) == 3, who,
                      ": xyz must be (B, N, 3), got ", p.xyz.defined() ? p.xyz.shape().str() : "undefined");
  const int64_t C = p.features.defined() ? p.features.size(-1) : 0;
  GEOGRAD_CHECK_SHAPE(C == in_channels, who, ": expected ", in_channels, " feature channels, got ", C);
  if (p.features.defined())
    GEOGRAD_CHECK_SHAPE(p.features.dim() == 3 && p.features.size(0) == p.xyz.size(0) &&
                            p.features.size(1) == p.xyz.size(1),
                        who, ": features ", p.features.shape().str(), " do not match xyz ", p.xyz.shape().str());
}

std::shared_ptr<nn::MLP> branch_mlp(const GroupScale& s, int64_t in_channels) {
  GEOGRAD_CHECK(!s.widths.empty(), "SetAbstraction: a scale needs at least one MLP width");
  return shared_mlp(with_input(3 + in_channels, s.widths));
}

}  // namespace

GroupMlp::GroupMlp(const GroupScale& s, int64_t in_channels, bool group_all)
    : scale(s), in_channels(in_channels), group_all(group_all) {
  GEOGRAD_CHECK(group_all || (s.radius > 0 && s.nsample > 0), "SetAbstraction: radius and nsample must be positive, got ",
                s.radius, " and ", s.nsample);
  mlp = register_module("mlp", branch_mlp(s, in_channels));
}

Tensor GroupMlp::forward(const PointSet& points, const Tensor& centres) {
  const int64_t B = points.xyz.size(0), N = points.xyz.size(1), M = centres.size(1);
  const auto first = mlp->at<nn::Linear>(0);
  // W [p_j, f_j] for every point: (B, N, C1); the bias is added by the norm (run_mlp).
  const Tensor per_point =
      linear(points.features.defined() ? concat({points.xyz, points.features}, -1) : points.xyz, first->weight);
  Tensor h;  // the first layer's pre-activation on the groups, (B, M * S, C1)
  int64_t S = N;
  if (group_all) {
    h = per_point;  // centre 0: nothing to subtract, one group of all points
  } else {
    S = scale.nsample;
    const Tensor idx = points::ball_query(points.xyz, centres, scale.radius, scale.nsample);  // (B, M, S)
    const Tensor centre_term = linear(centres, slice(first->weight, 1, 0, 3));             // (B, M, C1)
    h = reshape(gather_points(per_point, idx, "SetAbstraction") - unsqueeze(centre_term, 2), {B, M * S, -1});
  }
  return run_mlp(*mlp, reshape(h, {B, M, S, -1}), 1, /*max_over_points=*/true);  // (B, M, C)
}

SetAbstraction::SetAbstraction(int npoint, const std::vector<GroupScale>& scales, int64_t in_channels)
    : npoint(npoint), in_channels(in_channels), out_channels(0) {
  GEOGRAD_CHECK(npoint > 0, "SetAbstraction: npoint must be positive, got ", npoint);
  GEOGRAD_CHECK(!scales.empty(), "SetAbstraction: needs at least one scale");
  auto list = register_module("branches", std::make_shared<nn::ModuleList>());
  for (const GroupScale& s : scales) {
    branches.push_back(list->push_back(std::make_shared<GroupMlp>(s, in_channels, false)));
    out_channels += s.widths.back();
  }
}

SetAbstraction::SetAbstraction(const std::vector<int64_t>& widths, int64_t in_channels)
    : npoint(0), in_channels(in_channels) {
  auto list = register_module("branches", std::make_shared<nn::ModuleList>());
  GroupScale s;
  s.widths = widths;
  branches.push_back(list->push_back(std::make_shared<GroupMlp>(s, in_channels, true)));
  out_channels = widths.back();
}

PointSet SetAbstraction::forward(const PointSet& input) {
  check_points(input, in_channels, "SetAbstraction");
  const int64_t B = input.xyz.size(0), N = input.xyz.size(1);
  PointSet out;
  if (npoint == 0) {
    out.xyz = Tensor::zeros(Shape{B, 1, 3}, input.xyz.dtype());
  } else {
    GEOGRAD_CHECK_SHAPE(npoint <= N, "SetAbstraction: ", npoint, " centres asked of a cloud of ", N,
                        " points (npoint must not exceed N)");
    out.xyz = gather_points(input.xyz, points::farthest_point_sample(input.xyz, npoint), "SetAbstraction");
  }
  std::vector<Tensor> parts;
  for (const auto& b : branches) parts.push_back(b->forward(input, out.xyz));
  out.features = parts.size() == 1 ? parts[0] : concat(parts, -1);
  return out;
}

}  // namespace geograd::models::pointnet
