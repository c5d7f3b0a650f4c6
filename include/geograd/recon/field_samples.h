#pragma once
// Training samples for a learned implicit surface fitted to one oriented cloud:
// points with the signed distance to the surface the cloud samples (positive
// outside, the side the normals point to), as DeepSDF trains on.
//
// Near the surface (a share `near_share`, DeepSDF's 47/50): a cloud point p with
// unit normal n, chosen uniformly, moved along n by e ~ N(0, variance) for half of
// them and N(0, variance / 10) for the other half (DeepSDF's two perturbation
// variances, 0.005 and 0.0005, for shapes in the unit sphere). Its distance is at
// most |e| (the surface passes through p) and at most the distance to its nearest
// cloud point (the surface passes there too); the sample takes the smaller, with
// the sign of e, so a step across a thin part or into a concavity does not
// overstate it.
// In free space (the rest): uniform in the box [-1, 1]^3, signed by the normal of
// the nearest cloud point q (outside when (x - q) . n_q > 0), at the distance |x - q|.
//
// Deterministic in `seed`.
#include <cstdint>
#include <vector>

namespace geograd::recon {

struct FieldSampleOptions {
  int64_t count = 250000;
  double near_share = 47.0 / 50.0;
  double variance = 0.005;
  uint64_t seed = 0;
};

struct FieldSamples {
  std::vector<float> points;    // count x 3
  std::vector<float> distance;  // count, signed

  int64_t size() const { return static_cast<int64_t>(distance.size()); }
};

// xyz, normals: N x 3 (normals of unit length, consistently oriented), the cloud
// inside the unit sphere. Errors (geograd::Error): sizes that disagree, no points,
// count below 1, near_share outside [0, 1], variance not positive.
FieldSamples sample_signed_distances(const std::vector<double>& xyz, const std::vector<double>& normals,
                                     const FieldSampleOptions& options);

}  // namespace geograd::recon
