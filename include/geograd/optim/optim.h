#pragma once
// Optimisers, schedules and gradient clipping, in one include.
#include "geograd/optim/adam.h"
#include "geograd/optim/clip.h"
#include "geograd/optim/optimizer.h"
#include "geograd/optim/scheduler.h"
#include "geograd/optim/sgd.h"
