#pragma once
// record() with the ops of graph/ops.def registered; graph's op headers include this.
#include "geograd/ops/record.h"

#define GEOGRAD_OP(T) GEOGRAD_REGISTER_OP(T)
#include "geograd/graph/ops.def"
#undef GEOGRAD_OP
