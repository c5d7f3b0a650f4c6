#pragma once
// record() with the ops of mesh/ops.def registered; mesh's op headers include this.
#include "geograd/ops/record.h"

#define GEOGRAD_OP(T) GEOGRAD_REGISTER_OP(T)
#include "geograd/mesh/ops.def"
#undef GEOGRAD_OP
