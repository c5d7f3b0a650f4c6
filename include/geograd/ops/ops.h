#pragma once
// Every differentiable op and composite, in one include.
#include "geograd/ops/activation.h"
#include "geograd/ops/backward_clip.h"
#include "geograd/ops/dropout.h"
#include "geograd/ops/elementwise.h"
#include "geograd/ops/index.h"
#include "geograd/ops/linalg.h"
#include "geograd/ops/loss.h"
#include "geograd/ops/neighbor_linear.h"
#include "geograd/ops/normalize.h"
#include "geograd/ops/reduce.h"
#include "geograd/ops/shape.h"
#include "geograd/ops/where.h"
