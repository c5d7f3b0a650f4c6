#pragma once
// Pieces the PointNet and PointNet++ networks share, channels-last.
//   shared_mlp   the point-wise ("1x1 conv") MLP: Linear + BatchNorm + ReLU after
//                every layer, the last one included, as in both references
//                (biases kept before BN, as the TF reference's conv layers have them).
//   fc_head      the classification head: Linear + BN + ReLU + Dropout per hidden
//                width, then a plain Linear to the classes.
//   gather_points  rows of per-point tensors picked by an int32 index table.
#include <memory>
#include <vector>

#include "geograd/models/pointcloud/config.h"
#include "geograd/models/pointcloud/network.h"
#include "geograd/nn/mlp.h"

namespace geograd::models::pointnet {

// widths = {in, w1, ..., wn}: x (..., in) -> (..., wn); rank 2 or 3 (BatchNorm's).
// dropout p > 0 adds a Dropout after every ReLU.
std::shared_ptr<nn::MLP> shared_mlp(const std::vector<int64_t>& widths, double dropout = 0.0);

// widths = {in, hidden..., classes}: x (B, in) -> (B, classes). dropout p after each
// hidden layer (none after the last Linear).
std::shared_ptr<nn::MLP> fc_head(const std::vector<int64_t>& widths, double dropout);

// {in, widths...}: an MLP's widths from its input width and its layers'.
std::vector<int64_t> with_input(int64_t in, const std::vector<int64_t>& widths);

// Runs layers [begin, size) of an MLP built here: every Linear, BatchNorm, ReLU run
// (and a leading BatchNorm, ReLU pair, for an MLP entered after its first Linear,
// whose product x W^T the caller made: then x is that product without the bias,
// which the norm adds) is one linear_norm_act op with the layers' own parameters
// and running stats;
// other layers (Dropout, a last plain Linear) run as they are. Same result as
// mlp.forward, with one saved (rows, width) tensor per layer instead of three.
// x: (..., in) -> (..., out). max_over_points: then the max over dim -2,
// (..., N, in) -> (..., out), taken inside the last fused layer (its (rows, out)
// activation is never formed; see linear_norm_act).
Tensor run_mlp(const nn::MLP& mlp, const Tensor& x, size_t begin = 0, bool max_over_points = false);

// x: (B, N, in) -> (B, out): the max over points of run_mlp(mlp, x). In eval every
// cloud is independent, so the clouds run a few at a time and the widest
// (points, out) activations stay in cache instead of going through memory.
Tensor mlp_max_over_points(const nn::MLP& mlp, const Tensor& x);
// x: (B, N, C), idx: int32 (B, ...) with entries in [0, N) -> (B, ..., C):
// out[b, i..] = x[b, idx[b, i..]]. Differentiable in x (an index_select).
Tensor gather_points(const Tensor& x, const Tensor& idx, const char* who);

// Checks a batch against the config: xyz (B, N, 3) float with N > 1; features
// (B, N, input_features) exactly when input_features > 0; category (B,
// num_categories) exactly when num_categories > 0. Errors name `who`.
void check_batch(const pointcloud::PointBatch& batch, const pointcloud::PointModelConfig& config, const char* who);
// [x, batch.features] on the last dim, or x when there are no extra features.
Tensor append_features(const Tensor& x, const pointcloud::PointBatch& batch);

// The reference size scaled to a smaller cloud: ref * num_points / 1024, at least
// 1, never above ref (so the reference's 1024-point sizes are kept for larger clouds).
int scaled_npoint(int ref, int num_points);

}  // namespace geograd::models::pointnet
