#pragma once
// record() with the ops of recon/ops.def registered; recon's op headers include this.
#include "geograd/ops/record.h"

#define GEOGRAD_OP(T) GEOGRAD_REGISTER_OP(T)
#include "geograd/recon/ops.def"
#undef GEOGRAD_OP
