#pragma once
// Element types. F32 trains and runs models, F64 serves gradcheck and geometry,
// I32 holds indices (neighbour tables, gathers, pooling groups), I64 exists for
// checkpoints written elsewhere.
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "geograd/core/error.h"

namespace geograd {

enum class DType : uint8_t { F32, F64, I32, I64 };

constexpr size_t dtype_size(DType t) {
  return t == DType::F32 || t == DType::I32 ? 4 : 8;
}
constexpr const char* dtype_name(DType t) {
  switch (t) {
    case DType::F32: return "float32";
    case DType::F64: return "float64";
    case DType::I32: return "int32";
    case DType::I64: return "int64";
  }
  return "?";
}
constexpr bool is_floating(DType t) { return t == DType::F32 || t == DType::F64; }

template <class T> struct dtype_of;
template <> struct dtype_of<float> { static constexpr DType value = DType::F32; };
template <> struct dtype_of<double> { static constexpr DType value = DType::F64; };
template <> struct dtype_of<int32_t> { static constexpr DType value = DType::I32; };
template <> struct dtype_of<int64_t> { static constexpr DType value = DType::I64; };

// Calls f(T{}) with T = float or double according to t.
template <class F>
decltype(auto) dispatch_floating(DType t, const char* op, F&& f) {
  if (t == DType::F32) return f(float{});
  GEOGRAD_CHECK_SHAPE(t == DType::F64, op, ": expected a float32 or float64 tensor, got ", dtype_name(t));
  return f(double{});
}

}  // namespace geograd
