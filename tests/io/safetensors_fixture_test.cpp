// Interop with the reference implementation: tests/data/io/fixture.safetensors was
// written by Python's `safetensors` (tests/data/io/make_fixture.py). We read it
// value by value, and our rewrite of it must match the reference bytes.
// SafetensorsInterop.WritesTheRecipe also serves scripts/check_safetensors_interop.py,
// which points GEOGRAD_INTEROP_OUT at a path and reads the result in Python.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>

#include "geograd/io/safetensors.h"
#include "io/fixture_recipe.h"
#include "io/io_test_util.h"

using namespace geograd;
using namespace geograd::io;
using geograd::testing::fixture_recipe;
using geograd::testing::read_bytes;
using geograd::testing::ScratchDir;

namespace {

const std::string kFixture = std::string(GEOGRAD_TEST_DATA) + "/io/fixture.safetensors";

template <class T>
void expect_elements_equal(const Tensor& want, const Tensor& got, const std::string& name) {
  const T* w = want.data<T>();
  const T* g = got.data<T>();
  for (int64_t i = 0; i < want.numel(); ++i) {
    if constexpr (std::is_floating_point_v<T>) {
      if (std::isnan(w[i])) {
        EXPECT_TRUE(std::isnan(g[i])) << name << "[" << i << "]";
        continue;
      }
    }
    EXPECT_EQ(std::memcmp(&w[i], &g[i], sizeof(T)), 0) << name << "[" << i << "]: want " << w[i] << ", got " << g[i];
  }
}

void expect_matches_recipe(const TensorFile& got) {
  const TensorFile want = fixture_recipe();
  EXPECT_EQ(got.metadata, want.metadata);
  ASSERT_EQ(got.tensors.size(), want.tensors.size());
  for (const auto& [name, w] : want.tensors) {
    ASSERT_TRUE(got.tensors.count(name)) << "missing " << name;
    const Tensor& g = got.tensors.at(name);
    ASSERT_EQ(g.dtype(), w.dtype()) << name;
    ASSERT_EQ(g.shape(), w.shape()) << name;
    switch (w.dtype()) {
      case DType::F32: expect_elements_equal<float>(w, g, name); break;
      case DType::F64: expect_elements_equal<double>(w, g, name); break;
      case DType::I32: expect_elements_equal<int32_t>(w, g, name); break;
      case DType::I64: expect_elements_equal<int64_t>(w, g, name); break;
    }
  }
}

}  // namespace

TEST(SafetensorsInterop, ReadsTheReferenceWritersFileValueByValue) {
  expect_matches_recipe(read_safetensors(kFixture));
}

// The reference writes __metadata__ in hash-map order (ours is sorted), so the
// metadata object may differ in order but not in length; from the first tensor
// entry on, header and data must be byte-identical.
TEST(SafetensorsInterop, RewritesTheReferenceFileWithTheSameLayout) {
  ScratchDir dir;
  const std::string ours = dir.file("rewritten.safetensors");
  write_safetensors(ours, read_safetensors(kFixture));
  const std::string a = read_bytes(kFixture), b = read_bytes(ours);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.substr(0, 8), b.substr(0, 8));  // same header length, padding included
  const std::string first_entry = ",\"big\":{";  // I64 sorts first in the reference layout
  const size_t at = a.find(first_entry);
  ASSERT_NE(at, std::string::npos);
  EXPECT_EQ(b.find(first_entry), at);
  EXPECT_EQ(a.substr(at), b.substr(at));
}

TEST(SafetensorsInterop, WritesTheRecipe) {
  ScratchDir dir;
  const char* env = std::getenv("GEOGRAD_INTEROP_OUT");
  const std::string out = env && *env ? env : dir.file("recipe.safetensors");
  write_safetensors(out, fixture_recipe());
  expect_matches_recipe(read_safetensors(out));
}
