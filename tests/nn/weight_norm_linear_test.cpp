// WeightNormLinear: torch's names and initialisation, the re-parameterisation's
// invariance to the length of v, and finite-difference gradients in x, g and v.
#include "geograd/nn/linear.h"

#include <gtest/gtest.h>

#include "geograd/autograd/gradcheck.h"
#include "geograd/core/random.h"
#include "geograd/ops/elementwise.h"
#include "geograd/ops/reduce.h"

namespace geograd::nn {
namespace {

TEST(WeightNormLinear, StartsAsThePlainLinearWithTorchsNames) {
  manual_seed(7);
  Linear plain(5, 4);
  manual_seed(7);
  WeightNormLinear wn(5, 4);
  std::vector<std::string> names;
  for (const auto& [name, t] : wn.named_parameters()) names.push_back(name);
  EXPECT_EQ(names, (std::vector<std::string>{"bias", "weight_g", "weight_v"}));
  EXPECT_EQ(wn.weight_g.shape(), (Shape{4, 1}));
  EXPECT_EQ(wn.weight_v.to_vector<float>(), plain.weight.to_vector<float>());
  EXPECT_EQ(wn.bias.to_vector<float>(), plain.bias.to_vector<float>());
  const std::vector<float> w = wn.weight().to_vector<float>(), p = plain.weight.to_vector<float>();
  for (size_t i = 0; i < w.size(); ++i) EXPECT_NEAR(w[i], p[i], 1e-6);
}

TEST(WeightNormLinear, OutputIgnoresTheLengthOfV) {
  manual_seed(1);
  WeightNormLinear wn(3, 6);
  const Tensor x = Tensor::uniform(Shape{8, 3}, -1, 1);
  const std::vector<float> before = wn.forward(x).to_vector<float>();
  float* v = wn.weight_v.data<float>();
  for (int64_t i = 0; i < wn.weight_v.numel(); ++i) v[i] *= 3.5f;
  const std::vector<float> after = wn.forward(x).to_vector<float>();
  for (size_t i = 0; i < before.size(); ++i) EXPECT_NEAR(before[i], after[i], 1e-5);
}

TEST(WeightNormLinear, GradientsReachInputLengthAndDirection) {
  manual_seed(3);
  WeightNormLinear wn(4, 3);
  wn.to(DType::F64);
  Tensor x = Tensor::uniform(Shape{5, 4}, -1, 1, DType::F64);
  x.set_requires_grad();
  const GradcheckResult r = gradcheck([&](const std::vector<Tensor>& in) { return wn.forward(in[0]); },
                                      {x, wn.weight_g, wn.weight_v, wn.bias});
  EXPECT_TRUE(r.ok) << r.message;
}

}  // namespace
}  // namespace geograd::nn
