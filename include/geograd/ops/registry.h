#pragma once
// Names of all registered ops, in ops.def order.
#include <array>

#include "geograd/ops/ops.h"
#include "geograd/ops/fused_linear_norm.h"
// Registered ops declared outside ops/, next to the layers that use them.
#include "geograd/mesh/mesh_conv.h"
#include "geograd/mesh/mesh_pool.h"
#include "geograd/points/edge_conv.h"
#include "geograd/points/interpolate.h"

namespace geograd {

inline constexpr const char* registered_op_names[] = {
#define GEOGRAD_OP(T) ops::T::name,
#include "geograd/ops/ops.def"
#undef GEOGRAD_OP
};
inline constexpr size_t num_registered_ops = sizeof(registered_op_names) / sizeof(registered_op_names[0]);

}  // namespace geograd
