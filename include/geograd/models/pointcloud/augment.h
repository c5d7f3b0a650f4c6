#pragma once
// Applies a PointAugment (presets.h) to one cloud in place, drawing from `rng`.
#include <cstdint>

#include "geograd/core/random.h"
#include "geograd/models/pointcloud/presets.h"

namespace geograd::models::pointcloud {

// xyz: N x 3; normals: N x 3 or null; labels: N per-point labels or null (both
// follow the shuffle, normals the rotation).
void augment_cloud(float* xyz, float* normals, int32_t* labels, int64_t n, const PointAugment& options, Rng& rng);

}  // namespace geograd::models::pointcloud
