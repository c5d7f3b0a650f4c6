// Golden tests of MeshConv / MeshPool / MeshUnpool against the reference's
// algorithms run in PyTorch (tests/golden/make_meshcnn_goldens.py, through
// meshcnn_reference.py: dense union matrix, heapq, stale vertex-edge lists) on
// real SHREC and human_seg meshes:
//   conv: output and gradients, float64 within 1e-10 (relative to the largest
//         magnitude of each tensor), float32 within golden_util.h's bounds
//   pool: over three levels and back, in parity mode and float64: every level's
//         neighbour table and edge array exactly, the occurrences exactly, the
//         pooled and unpooled features and the input gradient within 1e-12.
// Float32 pooling is not compared: rounding may reorder near-equal priorities
// at the later levels, and then a different (equally valid) edge collapses.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "geograd/io/safetensors.h"
#include "geograd/mesh/mesh_conv.h"
#include "geograd/mesh/mesh_unpool.h"
#include "geograd/mesh/meshcnn_prepare.h"
#include "geograd/ops/elementwise.h"
#include "geograd/ops/reduce.h"
#include "golden/golden_util.h"

using namespace geograd;

namespace {

const std::string kGoldenDir = std::string(GEOGRAD_TEST_DATA) + "/../golden/data/";

// The strings of a JSON list of strings or numbers, as the generator writes them.
std::vector<std::string> json_items(const std::string& s) {
  std::vector<std::string> items;
  std::string cur;
  for (char ch : s) {
    if (ch == '[' || ch == ']' || ch == '"' || ch == ' ') continue;
    if (ch == ',') {
      items.push_back(cur);
      cur.clear();
    } else {
      cur += ch;
    }
  }
  if (!cur.empty()) items.push_back(cur);
  return items;
}

struct Golden {
  io::TensorFile file;
  std::vector<mesh::MeshTopology> meshes;
  std::vector<int64_t> rows;
  const Tensor& operator[](const std::string& name) const {
    auto it = file.tensors.find(name);
    if (it == file.tensors.end()) throw Error("golden file lacks tensor " + name);
    return it->second;
  }
};

// False (and the test skips) when the shared datasets are not there.
bool load(const std::string& name, Golden& g) {
  g.file = io::read_safetensors(kGoldenDir + name);
  for (const std::string& s : json_items(g.file.metadata.at("rows"))) g.rows.push_back(std::stoll(s));
  for (const std::string& rel : json_items(g.file.metadata.at("meshes"))) {
    const std::string path = std::string(GEOGRAD_SHARED_DATA) + "/" + rel;
    if (!std::filesystem::exists(path)) return false;
    g.meshes.push_back(mesh::make_topology(mesh::prepare_mesh(path).mesh));
  }
  return true;
}

double max_relative_error(const Tensor& got, const Tensor& want) {
  EXPECT_EQ(got.numel(), want.numel());
  const Tensor a = got.to(DType::F64), b = want.to(DType::F64);
  double worst = 0, scale = 1e-30;
  for (int64_t i = 0; i < b.numel(); ++i) scale = std::max(scale, std::abs(b.data<double>()[i]));
  for (int64_t i = 0; i < b.numel(); ++i)
    worst = std::max(worst, std::abs(a.data<double>()[i] - b.data<double>()[i]));
  return worst / scale;
}

bool same_ints(const Tensor& a, const Tensor& b) {
  return a.shape() == b.shape() && a.dtype() == b.dtype() && std::memcmp(a.raw_data(), b.raw_data(), a.nbytes()) == 0;
}

// (B, rows, 2) int32 edge arrays, -1 past each mesh's edges.
Tensor edge_table(const std::vector<mesh::MeshTopology>& meshes, int64_t rows) {
  Tensor t = Tensor::full(Shape{static_cast<int64_t>(meshes.size()), rows, 2}, -1, DType::I32);
  for (size_t b = 0; b < meshes.size(); ++b)
    std::copy(meshes[b].edges.begin(), meshes[b].edges.end(), t.data<int32_t>() + b * rows * 2);
  return t;
}

}  // namespace

TEST(MeshcnnGolden, MeshConvMatchesTorch) {
  Golden g;
  if (!load("meshcnn_conv.safetensors", g)) GTEST_SKIP() << "shared data not found under " << GEOGRAD_SHARED_DATA;
  const int64_t E = g.rows[0];
  const Tensor gemm = mesh::gemm_table(g.meshes, E);
  ASSERT_TRUE(same_ints(gemm, g["gemm"])) << "our edge table differs from the reference's";
  const Shape w_shape{g["weight"].size(0), g["weight"].numel() / g["weight"].size(0)};  // (O, C, 1, 5) -> (O, 5C)
  for (DType dt : {DType::F64, DType::F32}) {
    SCOPED_TRACE(dtype_name(dt));
    golden::check_step(g.file, dt, 1e-10, [&](const io::TensorFile& file, DType d, const golden::Judge& judge) {
      const auto& t = file.tensors;
      Tensor x = t.at("x").to(d).set_requires_grad();
      Tensor w = t.at("weight").to(d).view_as_shape(w_shape).set_requires_grad();
      Tensor b = t.at("bias").to(d).set_requires_grad();
      Tensor out = mesh::mesh_conv(x, gemm, w, b);
      out.backward(t.at("seed").to(d));
      golden::expect_close(out, t.at("out"), judge, "out");
      golden::expect_close(x.grad(), t.at("grad.x"), judge, "grad.x");
      golden::expect_close(w.grad(), t.at("grad.weight"), judge, "grad.weight");
      golden::expect_close(b.grad(), t.at("grad.bias"), judge, "grad.bias");
    });
  }
}

class MeshcnnGoldenPool : public ::testing::TestWithParam<std::string> {};

TEST_P(MeshcnnGoldenPool, ThreeLevelsDownAndBackMatchTorch) {
  Golden g;
  if (!load("meshcnn_pool_" + GetParam() + ".safetensors", g))
    GTEST_SKIP() << "shared data not found under " << GEOGRAD_SHARED_DATA;
  const std::vector<int64_t>& rows = g.rows;
  ASSERT_EQ(rows.size(), 4u);
  ASSERT_TRUE(same_ints(mesh::gemm_table(g.meshes, rows[0]), g["level0.gemm"]));
  ASSERT_TRUE(same_ints(edge_table(g.meshes, rows[0]), g["level0.edges"]));
  Tensor x0 = g["x0"].clone().set_requires_grad();
  Tensor x = x0;
  std::vector<mesh::MeshTopology> level = g.meshes;
  std::vector<std::vector<std::shared_ptr<const mesh::PoolHistory>>> history;
  for (int k = 1; k <= 3; ++k) {
    SCOPED_TRACE("level " + std::to_string(k));
    mesh::PoolResult r = mesh::mesh_pool(x, level, rows[k], {mesh::PoolMode::parity});
    const std::string p = "level" + std::to_string(k);
    EXPECT_TRUE(same_ints(r.gemm(), g[p + ".gemm"])) << "neighbour tables differ";
    EXPECT_TRUE(same_ints(edge_table(r.meshes, rows[k]), g[p + ".edges"])) << "edge arrays differ";
    EXPECT_LT(max_relative_error(r.x, g[p + ".x"]), 1e-12);
    const Tensor& occ = g[p + ".occurrences"];
    for (size_t b = 0; b < level.size(); ++b)
      for (int64_t j = 0; j < rows[k - 1]; ++j) {
        const auto& o = r.history[b]->occurrences;
        const double want = occ.data<double>()[b * rows[k - 1] + j];
        ASSERT_EQ(j < static_cast<int64_t>(o.size()) ? o[j] : 1.0, want) << "mesh " << b << " edge " << j;
      }
    history.push_back(r.history);
    level = r.meshes;
    x = r.x;
  }
  const Tensor x3 = x;
  for (int k = 2; k >= 0; --k) {
    const mesh::UnpoolResult u = mesh::mesh_unpool(x, history[k], rows[k]);
    EXPECT_TRUE(same_ints(u.gemm, g["level" + std::to_string(k) + ".gemm"])) << "unpool " << k;
    EXPECT_LT(max_relative_error(u.x, g["unpool" + std::to_string(k) + ".x"]), 1e-12) << "unpool " << k;
    x = u.x;
  }
  add(sum(mul(x3, g["w3"])), sum(mul(x, g["w0"]))).backward();
  EXPECT_LT(max_relative_error(x0.grad(), g["grad.x0"]), 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Datasets, MeshcnnGoldenPool, ::testing::Values("shrec", "human"));
