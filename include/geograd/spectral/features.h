#pragma once
// What `geograd features` writes: a mesh's spectral operators (operator_cache.h's
// layout) and its heat kernel signatures, "hks" (V, S), with the times in the
// metadata ("hks_times", comma-separated).
#include <string>

#include "geograd/spectral/operator_cache.h"

namespace geograd::spectral {

struct FeatureOptions {
  OperatorOptions operators;
  int hks_times = 16;     // the reference's HKS inputs: 16 times in logspace(-2, 0); 0: none
  bool normalize = false; // centre and scale to unit radius first, as DiffusionNet's datasets do
};

// The mesh centred on its vertex mean and scaled to a largest vertex distance of 1
// (diffusion_net.geometry.normalize_positions); throws Error for a mesh of one point.
io::TriangleSoup unit_radius(io::TriangleSoup mesh);

io::TensorFile mesh_features(const io::TriangleSoup& mesh, const FeatureOptions& options);

}  // namespace geograd::spectral
