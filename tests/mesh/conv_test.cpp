// MeshConv against a per-edge transcription of its formula (forward and
// backward, over several blocks and mesh groups), the face-swap invariance,
// the -1 and padding rules, the PyTorch weight layout, input errors and
// determinism across thread counts. Its gradcheck is in tests/ops/mesh_cases.cpp.
#include <gtest/gtest.h>

#include <cmath>

#include "geograd/core/parallel.h"
#include "geograd/mesh/mesh_conv.h"
#include "mesh/pool_fixtures.h"

using namespace geograd;
using namespace geograd::testing;

namespace {

// The 5 symmetric features of channel c of row e (mesh b), straight from the definition.
std::array<double, 5> features(const Tensor& x, const Tensor& gemm, int64_t b, int64_t e, int64_t c) {
  const int64_t E = x.size(1), C = x.size(2);
  auto at = [&](int32_t n) { return n < 0 ? 0.0 : x.data<double>()[(b * E + n) * C + c]; };
  const int32_t* n = gemm.data<int32_t>() + (b * E + e) * 4;
  const double xe = at(static_cast<int32_t>(e)), a = at(n[0]), bb = at(n[1]), cc = at(n[2]), d = at(n[3]);
  return {xe, a + cc, bb + d, std::abs(a - cc), std::abs(bb - d)};
}

struct Naive {
  std::vector<double> out, dx, dw, db;
};

// out = S W^T + bias per row; for L = sum(g * out): dW = g^T S, db = sum g, and
// dx by the chain rule through each feature.
Naive naive_conv(const Tensor& x, const Tensor& gemm, const Tensor& w, const Tensor& bias, const Tensor& g) {
  const int64_t B = x.size(0), E = x.size(1), C = x.size(2), O = w.size(0);
  const double* pw = w.data<double>();
  Naive r{std::vector<double>(B * E * O), std::vector<double>(B * E * C), std::vector<double>(O * 5 * C),
          std::vector<double>(O)};
  for (int64_t b = 0; b < B; ++b)
    for (int64_t e = 0; e < E; ++e) {
      const int32_t* n = gemm.data<int32_t>() + (b * E + e) * 4;
      for (int64_t o = 0; o < O; ++o) {
        const double go = g.data<double>()[(b * E + e) * O + o];
        double acc = bias.defined() ? bias.data<double>()[o] : 0.0;
        r.db[o] += go;
        for (int64_t c = 0; c < C; ++c) {
          const auto f = features(x, gemm, b, e, c);
          const double* wc = pw + o * 5 * C + 5 * c;
          for (int k = 0; k < 5; ++k) acc += wc[k] * f[k], r.dw[o * 5 * C + 5 * c + k] += go * f[k];
          auto xv = [&](int32_t m) { return m < 0 ? 0.0 : x.data<double>()[(b * E + m) * C + c]; };
          auto add = [&](int32_t m, double v) { if (m >= 0) r.dx[(b * E + m) * C + c] += v; };
          const double sac = (xv(n[0]) > xv(n[2])) - (xv(n[0]) < xv(n[2]));
          const double sbd = (xv(n[1]) > xv(n[3])) - (xv(n[1]) < xv(n[3]));
          add(static_cast<int32_t>(e), go * wc[0]);
          add(n[0], go * (wc[1] + sac * wc[3]));
          add(n[2], go * (wc[1] - sac * wc[3]));
          add(n[1], go * (wc[2] + sbd * wc[4]));
          add(n[3], go * (wc[2] - sbd * wc[4]));
        }
        r.out[(b * E + e) * O + o] = acc;
      }
    }
  return r;
}

void expect_near(const Tensor& t, const std::vector<double>& want, double tol, const char* what) {
  ASSERT_EQ(t.numel(), static_cast<int64_t>(want.size())) << what;
  const Tensor d = t.to(DType::F64);
  double worst = 0;
  for (int64_t i = 0; i < d.numel(); ++i) worst = std::max(worst, std::abs(d.data<double>()[i] - want[i]));
  EXPECT_LT(worst, tol) << what;
}

bool bitwise_equal(const Tensor& a, const Tensor& b) {
  return a.shape() == b.shape() && a.dtype() == b.dtype() && std::memcmp(a.raw_data(), b.raw_data(), a.nbytes()) == 0;
}

}  // namespace

// 3 meshes (closed, closed with a torus' genus, open and padded), 1920 rows
// each: several blocks per mesh and one dW group per mesh.
TEST(MeshConv, ForwardAndBackwardMatchPerEdgeFormula) {
  const auto meshes = topologies({icosphere(3), torus(20, 12), grid(15, 10)});
  const int64_t E = meshes[0].num_edges(), C = 8, O = 6;
  const Tensor gemm = mesh::gemm_table(meshes, E);
  Tensor x = random_tensor({3, E, C}, DType::F64, 1).set_requires_grad();
  Tensor w = random_tensor({O, 5 * C}, DType::F64, 2).set_requires_grad();
  Tensor bias = random_tensor({O}, DType::F64, 3).set_requires_grad();
  const Tensor g = random_tensor({3, E, O}, DType::F64, 4);
  const Naive want = naive_conv(x, gemm, w, bias, g);
  Tensor out = mesh::mesh_conv(x, gemm, w, bias);
  expect_near(out, want.out, 1e-12, "out");
  out.backward(g);
  expect_near(x.grad(), want.dx, 1e-11, "dx");
  expect_near(w.grad(), want.dw, 1e-9, "dw");
  expect_near(bias.grad(), want.db, 1e-10, "db");
}

TEST(MeshConv, Float32MatchesFloat64) {
  const auto meshes = topologies({icosphere(2), grid(6, 5)});
  const int64_t E = meshes[0].num_edges();
  const Tensor gemm = mesh::gemm_table(meshes, E);
  const Tensor x = random_tensor({2, E, 5}, DType::F64, 5), w = random_tensor({7, 25}, DType::F64, 6), b = random_tensor({7}, DType::F64, 7);
  const Tensor out64 = mesh::mesh_conv(x, gemm, w, b);
  const Tensor out32 = mesh::mesh_conv(x.to(DType::F32), gemm, w.to(DType::F32), b.to(DType::F32));
  expect_near(out32, out64.to_vector<double>(), 1e-5, "float32 out");
}

TEST(MeshConv, SwappingTheTwoFacesChangesNothing) {
  const auto meshes = topologies({icosphere(2), grid(7, 4)});
  const int64_t E = meshes[0].num_edges();
  const Tensor gemm = mesh::gemm_table(meshes, E);
  Tensor swapped = gemm.clone();
  int32_t* s = swapped.data<int32_t>();
  for (int64_t r = 0; r < 2 * E; ++r) std::swap(s[4 * r], s[4 * r + 2]), std::swap(s[4 * r + 1], s[4 * r + 3]);
  Tensor x = random_tensor({2, E, 4}, DType::F64, 8).set_requires_grad();
  const Tensor w = random_tensor({3, 20}, DType::F64, 9), b = random_tensor({3}, DType::F64, 10), g = random_tensor({2, E, 3}, DType::F64, 11);
  Tensor out = mesh::mesh_conv(x, gemm, w, b);
  Tensor out_swapped = mesh::mesh_conv(x, swapped, w, b);
  EXPECT_TRUE(bitwise_equal(out, out_swapped));  // a+c == c+a and |a-c| == |c-a| exactly
  out.backward(g);
  const Tensor dx = x.grad();
  x.zero_grad();
  out_swapped.backward(g);
  expect_near(x.grad(), dx.to_vector<double>(), 1e-13, "dx after the swap");
}

// -1 reads zeros: the same as pointing at an extra row of zeros.
TEST(MeshConv, MissingNeighbourReadsZero) {
  const auto meshes = topologies({grid(5, 4)});
  const int64_t E = meshes[0].num_edges();
  const Tensor gemm = mesh::gemm_table(meshes, E);
  Tensor to_zero_row = mesh::gemm_table(meshes, E + 1);
  int boundary_slots = 0;
  for (int64_t i = 0; i < 4 * E; ++i)
    if (to_zero_row.data<int32_t>()[i] < 0) to_zero_row.data<int32_t>()[i] = static_cast<int32_t>(E), ++boundary_slots;
  ASSERT_GT(boundary_slots, 0);
  for (int k = 0; k < 4; ++k) to_zero_row.data<int32_t>()[4 * E + k] = -1;
  const Tensor x = random_tensor({1, E, 3}, DType::F64, 12), w = random_tensor({2, 15}, DType::F64, 13);
  Tensor x_plus = Tensor::zeros({1, E + 1, 3}, DType::F64);
  std::copy(x.data<double>(), x.data<double>() + x.numel(), x_plus.data<double>());
  const Tensor a = mesh::mesh_conv(x, gemm, w), b = mesh::mesh_conv(x_plus, to_zero_row, w);
  for (int64_t i = 0; i < a.numel(); ++i) EXPECT_EQ(a.data<double>()[i], b.data<double>()[i]) << i;
}

TEST(MeshConv, PaddedRowsGiveOwnFeatureTermPlusBias) {
  const auto meshes = topologies({icosphere(0)});
  const int64_t E = 40;  // 30 real rows, 10 padded (all -1)
  const Tensor x = random_tensor({1, E, 2}, DType::F64, 14), w = random_tensor({3, 10}, DType::F64, 15), b = random_tensor({3}, DType::F64, 16);
  const Tensor out = mesh::mesh_conv(x, mesh::gemm_table(meshes, E), w, b);
  for (int64_t e = 30; e < E; ++e)
    for (int64_t o = 0; o < 3; ++o) {
      double want = b.data<double>()[o];
      for (int64_t c = 0; c < 2; ++c) want += w.data<double>()[o * 10 + 5 * c] * x.data<double>()[e * 2 + c];
      EXPECT_NEAR(out.data<double>()[e * 3 + o], want, 1e-14);
    }
}

// weight[o][c*5 + k] is PyTorch's Conv2d weight[o][c][0][k] in the reference's
// feature order [e, a+c, b+d, |a-c|, |b-d|].
TEST(MeshConv, WeightLayoutIsTorchConv2dReshaped) {
  const auto meshes = topologies({icosphere(1)});
  const int64_t E = meshes[0].num_edges(), C = 3;
  const Tensor gemm = mesh::gemm_table(meshes, E);
  const Tensor x = random_tensor({1, E, C}, DType::F64, 17);
  for (int64_t c = 0; c < C; ++c)
    for (int k = 0; k < 5; ++k) {
      Tensor w = Tensor::zeros({2, 5 * C}, DType::F64);
      w.data<double>()[1 * 5 * C + c * 5 + k] = 1.0;  // output channel 1 only
      const Tensor out = mesh::mesh_conv(x, gemm, w);
      for (int64_t e = 0; e < E; ++e) {
        ASSERT_EQ(out.data<double>()[e * 2], 0.0);
        ASSERT_EQ(out.data<double>()[e * 2 + 1], features(x, gemm, 0, e, c)[k]) << "c " << c << " k " << k;
      }
    }
}

TEST(MeshConv, RejectsBadInputsClearly) {
  const auto meshes = topologies({icosphere(0)});
  const Tensor gemm = mesh::gemm_table(meshes, 30);
  const Tensor x = random_tensor({1, 30, 2}, DType::F32, 18), w = random_tensor({4, 10}, DType::F32, 19);
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const ShapeError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  Tensor bad = gemm.clone();
  bad.data<int32_t>()[4 * 7 + 2] = 30;
  EXPECT_NE(message([&] { mesh::mesh_conv(x, bad, w); }).find("gemm[0][7][2] = 30"), std::string::npos);
  EXPECT_NE(message([&] { mesh::mesh_conv(x, gemm.to(DType::F32), w); }).find("int32"), std::string::npos);
  EXPECT_NE(message([&] { mesh::mesh_conv(x, gemm, random_tensor({4, 12}, DType::F32, 20)); }).find("(O, 10)"),
            std::string::npos);
  EXPECT_NE(message([&] { mesh::mesh_conv(x, gemm, w, random_tensor({3}, DType::F32, 21)); }).find("bias"), std::string::npos);
  EXPECT_NE(message([&] { mesh::mesh_conv(x, mesh::gemm_table(meshes, 31), w); }).find("(1, 30, 4)"),
            std::string::npos);
}

// Fixed blocks and mesh groups: the same bits at any thread count.
TEST(MeshConv, DeterministicAcrossThreadCounts) {
  const auto meshes = topologies({icosphere(3), torus(20, 12), icosphere(3), grid(15, 10)});
  const int64_t E = meshes[0].num_edges();
  const Tensor gemm = mesh::gemm_table(meshes, E);
  const Tensor g = random_tensor({4, E, 32}, DType::F32, 22);
  auto run = [&](int threads) {
    set_num_threads(threads);
    Tensor x = random_tensor({4, E, 16}, DType::F32, 23).set_requires_grad();
    Tensor w = random_tensor({32, 80}, DType::F32, 24).set_requires_grad();
    Tensor b = random_tensor({32}, DType::F32, 25).set_requires_grad();
    Tensor out = mesh::mesh_conv(x, gemm, w, b);
    out.backward(g);
    return std::vector<Tensor>{out, x.grad(), w.grad(), b.grad()};
  };
  const int before = num_threads();
  const auto one = run(1), two = run(2), again = run(2);
  set_num_threads(before);
  for (size_t i = 0; i < one.size(); ++i) {
    EXPECT_TRUE(bitwise_equal(one[i], two[i])) << "result " << i << " differs between 1 and 2 threads";
    EXPECT_TRUE(bitwise_equal(two[i], again[i])) << "result " << i << " differs between runs";
  }
}
