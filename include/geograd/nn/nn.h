#pragma once
// Every nn module, in one include.
#include "geograd/nn/activation.h"
#include "geograd/nn/container.h"
#include "geograd/nn/dropout.h"
#include "geograd/nn/init.h"
#include "geograd/nn/linear.h"
#include "geograd/nn/mlp.h"
#include "geograd/nn/module.h"
#include "geograd/nn/norm.h"
