#pragma once
// The MLP training step of the core benchmarks (also timed by PyTorch in
// bench/peer/bench_core.py, same shapes and the same step):
//   x (256, 256) -> Linear 1024 -> ReLU -> Linear 1024 -> ReLU -> Linear 1024 -> ReLU
//   -> Linear 10 -> cross_entropy against int32 labels; backward; Adam (lr 1e-3).
#include <memory>
#include <vector>

#include "geograd/core/random.h"
#include "geograd/nn/activation.h"
#include "geograd/nn/container.h"
#include "geograd/nn/linear.h"
#include "geograd/ops/loss.h"
#include "geograd/optim/adam.h"

namespace geograd::bench {

struct MlpWorkload {
  static constexpr int64_t kBatch = 256, kIn = 256, kHidden = 1024, kLayers = 3, kClasses = 10;

  MlpWorkload() {
    manual_seed(0);
    int64_t width = kIn;
    for (int i = 0; i < kLayers; ++i) {
      model.emplace_back<nn::Linear>(width, kHidden);
      model.emplace_back<nn::Activation>(nn::ActivationKind::Relu);
      width = kHidden;
    }
    model.emplace_back<nn::Linear>(width, kClasses);
    x = Tensor::normal({kBatch, kIn}, 0, 1);
    Rng rng(1);
    std::vector<int32_t> labels(kBatch);
    for (auto& l : labels) l = static_cast<int32_t>(rng.below(kClasses));
    y = Tensor::from_vector(labels, {kBatch});
    adam = std::make_unique<optim::Adam>(model.parameters(), optim::AdamOptions{});
  }

  // One training step; returns the loss.
  double step() {
    adam->zero_grad();
    const Tensor loss = cross_entropy(model.forward(x), y);
    loss.backward();
    adam->step();
    return loss.item();
  }

  // Multiply-adds of the forward pass, times 2 for flops, times 3 for forward +
  // the two backward GEMMs per layer.
  static double flops_per_step() {
    const double fwd = 2.0 * kBatch * (kIn * kHidden + (kLayers - 1) * kHidden * kHidden + kHidden * kClasses);
    return 3 * fwd;
  }

  nn::Sequential model;
  Tensor x, y;
  std::unique_ptr<optim::Adam> adam;
};

}  // namespace geograd::bench
