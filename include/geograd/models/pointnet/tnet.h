#pragma once
// PointNet's T-Net (Qi et al. 2017, §4.2): predicts a K x K transform of the points
// (K = 3) or of their features (K = 64 / 128), channels-last:
//   x (B, N, K) -> shared MLP K, 64, 128, 1024 (Linear + BN + ReLU) -> max over N
//   -> FC 512, 256 (BN + ReLU) -> FC K*K -> (B, K, K).
// The last FC starts with weight 0 and bias = flattened identity, so the initial
// transform is exactly I (TF reference; fxia22/yanx27 add I to a randomly
// initialised output instead, which starts away from I).
// Children: "mlp" (shared MLP), "fc" (MLP 1024 -> 256), "out" (Linear 256 -> K*K).
#include <memory>
#include <vector>

#include "geograd/nn/linear.h"
#include "geograd/nn/mlp.h"

namespace geograd::models::pointnet {

struct TNetOptions {
  std::vector<int64_t> point_widths{64, 128, 1024};  // shared MLP after the K inputs
  std::vector<int64_t> fc_widths{512, 256};          // FC layers before the K*K output
};

class TNet : public nn::Layer {
 public:
  explicit TNet(int64_t k, const TNetOptions& options = {});
  Tensor forward(const Tensor& x) override;

  int64_t k;
  std::shared_ptr<nn::MLP> mlp, fc;
  std::shared_ptr<nn::Linear> out;
};

// The orthogonality regulariser of a batch of transforms A (B, K, K), scalar:
//   0.5 * sum_b ||A_b A_b^T - I||_F^2
// the TF reference's tf.nn.l2_loss (summed over the batch, squared norm). The
// fxia22 / yanx27 ports use mean_b ||A A^T - I||_F instead; we keep the squared
// form, which is also smooth at A = I (where the unsquared norm has no gradient,
// and where the T-Net starts).
Tensor orthogonality_loss(const Tensor& a);

}  // namespace geograd::models::pointnet
