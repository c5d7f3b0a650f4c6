#pragma once
// The tensors and metadata of tests/data/io/fixture.safetensors, rebuilt in C++.
// Must match fixture_tensors() / fixture_metadata() in tests/data/io/make_fixture.py
// value for value (the Python side is the reference; keep the two in step).
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "geograd/io/safetensors.h"

namespace geograd::testing {

inline io::TensorFile fixture_recipe() {
  auto indexed = [](int n, auto f) {
    std::vector<decltype(f(0))> v;
    for (int i = 0; i < n; ++i) v.push_back(f(i));
    return v;
  };
  io::TensorFile f;
  f.tensors["weights"] = Tensor::from_vector(indexed(12, [](int i) { return static_cast<float>((i - 6) / 4.0); }), {3, 4});
  f.tensors["coords"] = Tensor::from_vector(indexed(12, [](int i) { return i / 7.0; }), {2, 3, 2});
  f.tensors["faces"] = Tensor::from_vector(indexed(12, [](int i) { return int32_t{i * 3 - 5}; }), {4, 3});
  f.tensors["big"] = Tensor::from_vector(
      std::vector<int64_t>{INT64_MIN, -1, (int64_t{1} << 62) + 1, INT64_MAX}, {4});
  f.tensors["scalar"] = Tensor::from_vector(std::vector<float>{0.1f}, {});
  f.tensors["empty"] = Tensor::zeros({0, 5}, DType::F32);
  f.tensors["deep"] = Tensor::from_vector(indexed(12, [](int i) { return i * 0.5 - 3; }), {1, 2, 1, 3, 1, 2});
  f.tensors["special"] = Tensor::from_vector(
      std::vector<float>{std::numeric_limits<float>::quiet_NaN(), INFINITY, -INFINITY, -0.0f, 1e-40f,
                         std::numeric_limits<float>::max()},
      {6});
  f.tensors["encoder.layer.0.bias"] = Tensor::from_vector(indexed(5, [](int i) { return float(i); }), {5});
  f.metadata = {
      {"format", "geograd-fixture-v1"},
      {"config", R"({"k": 16, "classes": ["chair", "table"]})"},
      {"unicode", "M\xC3\xB6" "bius strip \xE2\x80\x94 \xE2\x9C\x93 \xE5\xBD\xA2\xE7\x8A\xB6"},
      {"escapes", "tab\there \"quoted\" back\\slash\nnewline"},
  };
  return f;
}

}  // namespace geograd::testing
