// Golden tests of PointNet's T-Net and a PointNet++ SSG set abstraction against
// the references' form in PyTorch (tests/golden/make_pointnet_goldens.py): one
// training-mode forward and backward from the file's weights and inputs must
// reproduce the outputs, the loss, every gradient and the BN running statistics
// after the step, in float32 within 1e-4 and float64 within 1e-10 (max-norm
// relative, golden_util.h); the SA's FPS and ball-query tables exactly.
#include <gtest/gtest.h>

#include "geograd/models/pointnet/set_abstraction.h"
#include "geograd/models/pointnet/tnet.h"
#include "geograd/ops/elementwise.h"
#include "geograd/ops/reduce.h"
#include "geograd/points/sampling.h"
#include "golden/golden_util.h"

using namespace geograd;
using namespace geograd::models::pointnet;

namespace {

double rtol_of(DType d) { return d == DType::F32 ? 1e-4 : 1e-10; }

class PointNetGolden : public ::testing::TestWithParam<DType> {};

}  // namespace

TEST_P(PointNetGolden, TNet) {
  const DType dtype = GetParam();
  const double rtol = rtol_of(dtype);
  const io::TensorFile file = golden::read_golden("pointnet_tnet.safetensors");
  const auto& t = file.tensors;
  TNetOptions widths;
  widths.point_widths = {16, 32, 64};
  widths.fc_widths = {32, 16};
  TNet tnet(3, widths);
  tnet.load_state(golden::with_prefix(file, "state."));
  tnet.to(dtype);
  tnet.train();
  Tensor x = t.at("input").to(dtype).set_requires_grad();
  const Tensor out = tnet.forward(x);
  const Tensor reg = orthogonality_loss(out);
  const Tensor loss = sum(out * t.at("R").to(dtype)) + reg;
  loss.backward();
  golden::expect_close(out, t.at("output"), rtol, "output");
  golden::expect_close(reg, t.at("regularizer"), rtol, "regularizer");
  golden::expect_close(loss, t.at("loss"), rtol, "loss");
  golden::expect_close(x.grad(), t.at("grad.input"), rtol, "grad.input");
  golden::expect_model_matches(tnet, file, rtol, "grad.", "state_after.", {"input"});
}

TEST_P(PointNetGolden, SetAbstractionSsg) {
  const DType dtype = GetParam();
  const double rtol = rtol_of(dtype);
  const io::TensorFile file = golden::read_golden("pointnet_sa.safetensors");
  const auto& t = file.tensors;
  Tensor xyz = t.at("xyz").to(dtype).set_requires_grad();
  Tensor features = t.at("features").to(dtype).set_requires_grad();

  // The index tables: farthest point sampling from index 0, ball query in index order.
  const Tensor fps = geograd::points::farthest_point_sample(xyz.detach(), 16);
  EXPECT_EQ(fps.to_vector<int32_t>(), t.at("fps_idx").to_vector<int32_t>());
  const Tensor centres = t.at("new_xyz").to(dtype);
  EXPECT_EQ(geograd::points::ball_query(xyz.detach(), centres, 0.3, 8).to_vector<int32_t>(),
            t.at("ball_idx").to_vector<int32_t>());

  SetAbstraction sa(16, {{0.3, 8, {16, 32}}}, 4);
  sa.load_state(golden::with_prefix(file, "state."));
  sa.to(dtype);
  sa.train();
  const PointSet out = sa.forward({xyz, features});
  const Tensor loss = sum(out.features * t.at("R").to(dtype));
  loss.backward();
  golden::expect_close(out.xyz, t.at("new_xyz"), rtol, "new_xyz");
  golden::expect_close(out.features, t.at("output"), rtol, "output");
  golden::expect_close(loss, t.at("loss"), rtol, "loss");
  golden::expect_close(xyz.grad(), t.at("grad.xyz"), rtol, "grad.xyz");
  golden::expect_close(features.grad(), t.at("grad.features"), rtol, "grad.features");
  golden::expect_model_matches(sa, file, rtol, "grad.", "state_after.", {"xyz", "features"});
}

INSTANTIATE_TEST_SUITE_P(PyTorch, PointNetGolden, ::testing::Values(DType::F32, DType::F64),
                         [](const auto& info) { return std::string(dtype_name(info.param)); });
