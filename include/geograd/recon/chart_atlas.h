#pragma once
// A texture atlas: every chart's UVs moved into [0, 1]^2 side by side, without
// overlap, at one common scale (so texel density is the same on every chart).
// Shelf packing of the charts' UV bounding boxes: tallest first, left to right on
// shelves as wide as the square root of the boxes' total area (at least the
// widest box), a gap of 1% of that width between boxes; then one uniform scale so
// the packed rectangle's longer side is 1.
#include <cstdint>
#include <vector>

#include "geograd/recon/charts.h"

namespace geograd::recon {

struct ChartAtlas {
  // Per chart c, per chart vertex v: texcoords[2 * (offsets[c] + v) + {0, 1}].
  std::vector<double> texcoords;
  std::vector<int64_t> offsets;  // charts + 1
  double scale = 1;              // atlas units per 3-D unit
};

ChartAtlas pack_charts(const std::vector<Chart>& charts);

}  // namespace geograd::recon
