// Builds a tiny graph, runs forward and backward, prints the loss and gradients.
// loss = sum(relu(x W^T + b)^2) with x (2, 2), W (2, 2), b (2); the expected
// numbers (worked out by hand) are checked by tests/consumer.
#include <cstdio>

#include "geograd/ops/ops.h"

int main() {
  using geograd::Tensor;
  const Tensor x = Tensor::from_vector<float>({1, 2, 3, 4}, {2, 2});
  Tensor w = Tensor::from_vector<float>({0.5f, -1, 2, 0.25f}, {2, 2});
  Tensor b = Tensor::from_vector<float>({0.1f, -0.2f}, {2});
  w.set_requires_grad();
  b.set_requires_grad();

  const Tensor loss = geograd::sum(geograd::square(geograd::relu(geograd::linear(x, w, b))));
  loss.backward();

  const auto gw = w.grad().to_vector<float>();
  const auto gb = b.grad().to_vector<float>();
  std::printf("loss=%.4f dW=[%.4f %.4f %.4f %.4f] db=[%.4f %.4f]\n", loss.item(), gw[0], gw[1], gw[2], gw[3],
              gb[0], gb[1]);
  return 0;
}
