#pragma once
// record() with the ops of spectral/ops.def registered; spectral's op headers include this.
#include "geograd/ops/record.h"

#define GEOGRAD_OP(T) GEOGRAD_REGISTER_OP(T)
#include "geograd/spectral/ops.def"
#undef GEOGRAD_OP
