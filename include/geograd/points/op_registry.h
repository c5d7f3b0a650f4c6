#pragma once
// record() with the ops of points/ops.def registered; points's op headers include this.
#include "geograd/ops/record.h"

#define GEOGRAD_OP(T) GEOGRAD_REGISTER_OP(T)
#include "geograd/points/ops.def"
#undef GEOGRAD_OP
