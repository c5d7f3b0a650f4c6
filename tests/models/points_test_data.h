#pragma once
// Shared by the point-model tests: a toy, linearly separable point-cloud dataset
// written as .xyz files, and a tiny network (per-point Linear + ReLU, max over
// the points, Linear; for seg the global feature is added back to each point)
// standing in for DGCNN / PointNet in tests of data, training and checkpoints.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "geograd/core/random.h"
#include "geograd/models/pointcloud/config.h"
#include "geograd/models/pointcloud/network.h"
#include "geograd/nn/linear.h"
#include "geograd/ops/ops.h"
#include "geograd/optim/adam.h"

namespace geograd::testing {

// A batch of B clouds of N points uniform in [-1, 1]^3, drawn after manual_seed(seed).
inline models::pointcloud::PointBatch random_batch(int64_t B, int64_t N, uint64_t seed) {
  manual_seed(seed);
  models::pointcloud::PointBatch b;
  b.xyz = Tensor::uniform(Shape{B, N, 3}, -1, 1);
  return b;
}

// The loss (cross-entropy + the network's auxiliary loss) at the first and the
// last of `steps` Adam steps on one fixed batch: an overfit check.
inline std::pair<double, double> fit_fixed_batch(models::pointcloud::PointNetwork& net,
                                                 const models::pointcloud::PointBatch& batch, const Tensor& target,
                                                 int steps = 15) {
  optim::Adam opt(net.parameters(), {});
  double first = 0, last = 0;
  for (int step = 0; step < steps; ++step) {
    opt.zero_grad();
    const Tensor logits = net.forward(batch);  // before auxiliary_loss(), which it sets
    const Tensor aux = net.auxiliary_loss();
    Tensor loss = aux.defined() ? cross_entropy(logits, target) + aux : cross_entropy(logits, target);
    loss.backward();
    opt.step();
    (step == 0 ? first : last) = loss.item();
  }
  return {first, last};
}

// Largest absolute difference of two tensors of the same shape, in float64.
inline double max_abs_diff(const Tensor& a, const Tensor& b) {
  EXPECT_EQ(a.shape(), b.shape());
  const auto x = a.to(DType::F64).to_vector<double>(), y = b.to(DType::F64).to_vector<double>();
  double d = 0;
  for (size_t i = 0; i < x.size(); ++i) d = std::max(d, std::abs(x[i] - y[i]));
  return d;
}

// "x y z" lines, or "x y z nx ny nz" when normals (N x 3 as xyz) are given.
inline void write_xyz(const std::string& path, const std::vector<float>& xyz, const std::vector<float>& normals = {}) {
  std::ofstream out(path);
  for (size_t i = 0; i + 2 < xyz.size(); i += 3) {
    out << xyz[i] << " " << xyz[i + 1] << " " << xyz[i + 2];
    if (!normals.empty()) out << " " << normals[i] << " " << normals[i + 1] << " " << normals[i + 2];
    out << "\n";
  }
}

// Class "disc": points in the xz-plane (y = 0); class "line": points on the y axis.
// Separable whatever the rotation about y, scaling or jitter of the recipes.
inline std::vector<float> toy_cloud(bool line, int n, Rng& rng) {
  std::vector<float> p(3 * n);
  for (int i = 0; i < n; ++i) {
    if (line) {
      p[3 * i + 1] = static_cast<float>(rng.uniform(-1, 1));
    } else {
      const double a = rng.uniform() * 6.283185307179586, r = std::sqrt(rng.uniform());
      p[3 * i] = static_cast<float>(r * std::cos(a));
      p[3 * i + 2] = static_cast<float>(r * std::sin(a));
    }
  }
  return p;
}

// <root>/{disc,line}/{train,test}/<n>.xyz
inline void write_toy_dataset(const std::filesystem::path& root, int train_per_class, int test_per_class,
                              int points) {
  Rng rng(7);
  for (const char* cls : {"disc", "line"})
    for (const char* split : {"train", "test"}) {
      const std::filesystem::path dir = root / cls / split;
      std::filesystem::create_directories(dir);
      const int n = std::string(split) == "train" ? train_per_class : test_per_class;
      for (int i = 0; i < n; ++i)
        write_xyz((dir / (std::string(cls) + "_" + std::to_string(i) + ".xyz")).string(),
                  toy_cloud(std::string(cls) == "line", points, rng));
    }
}

class TinyPointNetwork : public models::pointcloud::PointNetwork {
 public:
  explicit TinyPointNetwork(const models::pointcloud::PointModelConfig& c) : seg_(c.task == geograd::models::Task::Segmentation) {
    point_ = register_module("point", std::make_shared<nn::Linear>(3, 16));
    head_ = register_module("head", std::make_shared<nn::Linear>(16, c.num_classes));
  }
  Tensor forward(const models::pointcloud::PointBatch& batch) override {
    const Tensor h = relu(point_->forward(batch.xyz));       // (B, N, 16)
    const Tensor g = max(h, {1}, true);                        // (B, 1, 16)
    return seg_ ? head_->forward(h + g) : head_->forward(reshape(g, {g.size(0), g.size(2)}));
  }

 private:
  bool seg_;
  std::shared_ptr<nn::Linear> point_, head_;
};

}  // namespace geograd::testing
