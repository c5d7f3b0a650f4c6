// Golden tests of PointNet's T-Net and a PointNet++ SSG set abstraction against
// the references' form in PyTorch (tests/golden/make_pointnet_goldens.py): one
// training-mode forward and backward from the file's weights and inputs must
// reproduce the outputs, the loss, every gradient and the BN running statistics
// after the step, in float64 within 1e-10 (max-norm relative) and float32 within
// the bounds golden_util.h derives from float64; the SA's FPS and ball-query
// tables exactly.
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

class PointNetGolden : public ::testing::TestWithParam<DType> {};

}  // namespace

TEST_P(PointNetGolden, TNet) {
  golden::check_step(golden::read_golden("pointnet_tnet.safetensors"), GetParam(), 1e-10,
                     [](const io::TensorFile& file, DType dtype, const golden::Judge& judge) {
                       const auto& t = file.tensors;
                       TNetOptions widths;
                       widths.point_widths = {16, 32, 64};
                       widths.fc_widths = {32, 16};
                       TNet tnet(3, widths);
                       tnet.to(dtype);
                       tnet.load_state(golden::with_prefix(file, "state."));
                       tnet.train();
                       Tensor x = t.at("input").to(dtype).set_requires_grad();
                       const Tensor out = tnet.forward(x);
                       const Tensor reg = orthogonality_loss(out);
                       const Tensor loss = sum(out * t.at("R").to(dtype)) + reg;
                       loss.backward();
                       golden::expect_close(out, t.at("output"), judge, "output");
                       golden::expect_close(reg, t.at("regularizer"), judge, "regularizer");
                       golden::expect_close(loss, t.at("loss"), judge, "loss");
                       golden::expect_close(x.grad(), t.at("grad.input"), judge, "grad.input");
                       golden::expect_model_matches(tnet, file, judge, "grad.", "state_after.", {"input"});
                     });
}

TEST_P(PointNetGolden, SetAbstractionSsg) {
  const DType dtype = GetParam();
  const io::TensorFile file = golden::read_golden("pointnet_sa.safetensors");
  const auto& t = file.tensors;

  // The index tables: farthest point sampling from index 0, ball query in index order.
  const Tensor xyz = t.at("xyz").to(dtype);
  EXPECT_EQ(geograd::points::farthest_point_sample(xyz, 16).to_vector<int32_t>(), t.at("fps_idx").to_vector<int32_t>());
  EXPECT_EQ(geograd::points::ball_query(xyz, t.at("new_xyz").to(dtype), 0.3, 8).to_vector<int32_t>(),
            t.at("ball_idx").to_vector<int32_t>());

  golden::check_step(file, dtype, 1e-10, [](const io::TensorFile& f, DType dt, const golden::Judge& judge) {
    const auto& ft = f.tensors;
    Tensor points = ft.at("xyz").to(dt).set_requires_grad();
    Tensor features = ft.at("features").to(dt).set_requires_grad();
    SetAbstraction sa(16, {{0.3, 8, {16, 32}}}, 4);
    sa.to(dt);
    sa.load_state(golden::with_prefix(f, "state."));
    sa.train();
    const PointSet out = sa.forward({points, features});
    const Tensor loss = sum(out.features * ft.at("R").to(dt));
    loss.backward();
    golden::expect_close(out.xyz, ft.at("new_xyz"), judge, "new_xyz");
    golden::expect_close(out.features, ft.at("output"), judge, "output");
    golden::expect_close(loss, ft.at("loss"), judge, "loss");
    golden::expect_close(points.grad(), ft.at("grad.xyz"), judge, "grad.xyz");
    golden::expect_close(features.grad(), ft.at("grad.features"), judge, "grad.features");
    golden::expect_model_matches(sa, f, judge, "grad.", "state_after.", {"xyz", "features"});
  });
}

INSTANTIATE_TEST_SUITE_P(PyTorch, PointNetGolden, ::testing::Values(DType::F32, DType::F64),
                         [](const auto& info) { return std::string(dtype_name(info.param)); });
