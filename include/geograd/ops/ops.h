#pragma once
// Every differentiable op and composite, in one include.
#include "geograd/ops/elementwise.h"
#include "geograd/ops/linalg.h"
#include "geograd/ops/reduce.h"
#include "geograd/ops/shape.h"
