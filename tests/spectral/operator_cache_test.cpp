#include "geograd/spectral/operator_cache.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "io/io_test_util.h"
#include "spectral/spectral_test_util.h"

namespace geograd::spectral {
namespace {

const OperatorOptions kOptions{16};

void expect_same(const Operators& a, const Operators& b) {
  EXPECT_EQ(a.mass, b.mass);
  EXPECT_EQ(a.basis.values, b.basis.values);
  EXPECT_EQ(a.basis.vectors, b.basis.vectors);
  EXPECT_EQ(a.frames.x, b.frames.x);
  EXPECT_EQ(a.frames.normal, b.frames.normal);
  EXPECT_EQ(testing::dense(a.laplacian), testing::dense(b.laplacian));
  EXPECT_EQ(testing::dense(a.gradient.x), testing::dense(b.gradient.x));
  EXPECT_EQ(testing::dense(a.gradient.y), testing::dense(b.gradient.y));
}

TEST(OperatorCache, MissThenHitWithTheSameOperators) {
  testing::ScratchDir dir;
  const io::TriangleSoup mesh = testing::torus(12, 8);
  const std::string cache = dir.file("ops");  // created on the first write
  const CachedOperators first = cached_operators(mesh, kOptions, cache);
  EXPECT_FALSE(first.hit);
  EXPECT_TRUE(std::filesystem::exists(operator_cache_path(cache, mesh, kOptions)));
  const CachedOperators second = cached_operators(mesh, kOptions, cache);
  EXPECT_TRUE(second.hit);
  expect_same(first.operators, compute_operators(mesh, kOptions));
  expect_same(second.operators, first.operators);
  // The file is plain safetensors: evecs (V, k) row-major.
  const io::TensorFile file = io::read_safetensors(operator_cache_path(cache, mesh, kOptions));
  EXPECT_EQ(file.tensors.at("evecs").shape(), (Shape{mesh.num_vertices(), 16}));
  EXPECT_EQ(file.tensors.at("evecs").data<double>()[1], first.operators.basis.vectors(0, 1));
  EXPECT_EQ(file.metadata.at("format"), "geograd.spectral_operators");
}

TEST(OperatorCache, ChangedMeshOrOptionsMiss) {
  testing::ScratchDir dir;
  const io::TriangleSoup mesh = testing::torus(12, 8);
  cached_operators(mesh, kOptions, dir.path().string());
  io::TriangleSoup moved = mesh;
  moved.vertices[5] += 1e-9;
  EXPECT_NE(operator_cache_path(dir.path().string(), moved, kOptions), operator_cache_path(dir.path().string(), mesh, kOptions));
  EXPECT_FALSE(cached_operators(moved, kOptions, dir.path().string()).hit);
  EXPECT_FALSE(cached_operators(mesh, {12}, dir.path().string()).hit);
  EXPECT_TRUE(cached_operators(mesh, kOptions, dir.path().string()).hit);
}

TEST(OperatorCache, CorruptTruncatedOrForeignFilesAreRecomputed) {
  testing::ScratchDir dir;
  const std::string cache = dir.path().string();
  const io::TriangleSoup mesh = testing::torus(12, 8), other = testing::icosphere(2);
  const std::string path = operator_cache_path(cache, mesh, kOptions);
  const Operators reference = cached_operators(mesh, kOptions, cache).operators;
  const std::string bytes = testing::read_bytes(path);
  for (const std::string& broken : {bytes.substr(0, bytes.size() / 2), std::string("garbage"), std::string()}) {
    testing::write_bytes(path, broken);
    const CachedOperators again = cached_operators(mesh, kOptions, cache);
    EXPECT_FALSE(again.hit);
    EXPECT_NE(again.reason.find(path), std::string::npos) << again.reason;
    expect_same(again.operators, reference);
    EXPECT_TRUE(cached_operators(mesh, kOptions, cache).hit) << "the bad file was replaced";
  }
  // A well-formed file whose CSR offsets point past the entries (hand-edited).
  io::TensorFile edited = operators_file(mesh, reference);
  edited.tensors.at("gradX.row_offsets").data<int32_t>()[1] = 1 << 20;
  io::write_safetensors(path, edited);
  const CachedOperators after_edit = cached_operators(mesh, kOptions, cache);
  EXPECT_FALSE(after_edit.hit);
  EXPECT_NE(after_edit.reason.find("'gradX' row offsets decrease or overrun its entries at row 0"), std::string::npos)
      << after_edit.reason;
  // Another mesh's operators under this mesh's name (a hash collision): a miss.
  cached_operators(other, kOptions, cache);
  std::filesystem::copy_file(operator_cache_path(cache, other, kOptions), path,
                             std::filesystem::copy_options::overwrite_existing);
  const CachedOperators collided = cached_operators(mesh, kOptions, cache);
  EXPECT_FALSE(collided.hit);
  EXPECT_NE(collided.reason.find("expected"), std::string::npos) << collided.reason;
}

}  // namespace
}  // namespace geograd::spectral
