// DiffusionNet against the reference's layers.py (tests/golden/make_diffusionnet_goldens.py)
// on one real mesh with the reference's operators: the output, the loss, the
// input's gradient and every parameter's (diffusion times, the complex-linear
// gradient features, the MLPs, the first and last linear layers), in float64
// within 1e-10 (max-norm relative) and in float32 within golden_util.h's bounds.
#include <gtest/gtest.h>

#include "geograd/models/diffusionnet/network.h"
#include "geograd/ops/elementwise.h"
#include "geograd/ops/reduce.h"
#include "golden/golden_util.h"

using namespace geograd;
namespace dn = geograd::models::diffusionnet;

namespace {

std::shared_ptr<const spectral::SparseOperator> csr_operator(const io::TensorFile& f, const std::string& name,
                                                             int64_t n) {
  const auto& t = f.tensors;
  const std::vector<int32_t> offsets = t.at(name + ".row_offsets").to_vector<int32_t>();
  const std::vector<int32_t> columns = t.at(name + ".columns").to_vector<int32_t>();
  const std::vector<double> values = t.at(name + ".values").to(DType::F64).to_vector<double>();
  std::vector<Eigen::Triplet<double>> entries;
  for (int64_t i = 0; i < n; ++i)
    for (int32_t p = offsets[i]; p < offsets[i + 1]; ++p) entries.emplace_back(static_cast<int>(i), columns[p], values[p]);
  spectral::SparseMatrix m(n, n);
  m.setFromTriplets(entries.begin(), entries.end());
  return spectral::sparse_operator(m);
}

golden::Step network_step(dn::NetworkConfig config) {
  return [config](const io::TensorFile& f, DType dt, const golden::Judge& judge) {
    const auto& t = f.tensors;
    dn::DiffusionNet net(config);
    net.to(dt);
    net.load_state(golden::with_prefix(f, "state."));  // strict
    net.train();
    spectral::OperatorTensors ops;
    ops.basis.mass = t.at("mass").to(dt);
    ops.basis.evals = t.at("evals").to(dt);
    ops.basis.evecs = t.at("evecs").to(dt);
    const int64_t V = ops.num_vertices();
    ops.grad_x = csr_operator(f, "gradX", V);
    ops.grad_y = csr_operator(f, "gradY", V);
    const Tensor faces = t.at("faces").view_as_shape(Shape{t.at("faces").numel()});
    Tensor x = t.at("input").to(dt);
    x.set_requires_grad();
    const Tensor out = net.forward(x, ops, faces);
    const Tensor loss = sum(out * t.at("R").to(dt));
    loss.backward();
    golden::expect_close(out, t.at("output"), judge, "output");
    golden::expect_close(loss, t.at("loss"), judge, "loss");
    golden::expect_close(x.grad(), t.at("grad.input"), judge, "grad.input");
    golden::expect_model_matches(net, f, judge, "grad.", "state_after.", {"input"});
  };
}

dn::NetworkConfig config(int64_t in, int64_t out, int64_t width, dn::Readout readout, bool rotations) {
  dn::NetworkConfig c;
  c.in_channels = in, c.out_channels = out, c.width = width, c.blocks = 4;
  c.dropout = false;  // random: off on both sides
  c.gradient_rotations = rotations;
  c.readout = readout;
  return c;
}

class DiffusionNetGolden : public ::testing::TestWithParam<DType> {};

}  // namespace

TEST_P(DiffusionNetGolden, GlobalMeanWithGradientRotations) {
  golden::check_step(golden::read_golden("diffusionnet_global_mean.safetensors"), GetParam(), 1e-10,
                     network_step(config(16, 5, 12, dn::Readout::GlobalMean, true)));
}

TEST_P(DiffusionNetGolden, FacesWithoutGradientRotations) {
  golden::check_step(golden::read_golden("diffusionnet_faces.safetensors"), GetParam(), 1e-10,
                     network_step(config(3, 4, 8, dn::Readout::Faces, false)));
}

INSTANTIATE_TEST_SUITE_P(Dtypes, DiffusionNetGolden, ::testing::Values(DType::F64, DType::F32),
                         [](const ::testing::TestParamInfo<DType>& info) {
                           return info.param == DType::F64 ? "f64" : "f32";
                         });
