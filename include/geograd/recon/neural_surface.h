#pragma once
// A learned implicit surface fitted to one oriented point cloud, then meshed by
// marching cubes (recon/marching_cubes.h).
//
//   SignedDistance  DeepSDF's decoder (recon/field_decoders.h, SdfDecoder without a
//                   latent code) regressing the signed distance under DeepSDF's
//                   clamped L1 loss (delta 0.1); the mesh is its level 0.
//   Occupancy       Occupancy Networks' decoder (OccupancyDecoder) classifying
//                   inside / outside under binary cross-entropy on its logit; the
//                   mesh is the occupancy's level 0.5, which is the logit's level 0
//                   (marched on the logit, as the reference's generator does).
//
// Both fit the samples of recon/field_samples.h (drawn once, `samples` of them):
// the cloud is first centred on its bounding box and scaled into the sphere of
// radius 1 / 1.03 (DeepSDF's normalisation), and the mesh is scaled back. Adam at
// `lr` over `steps` random batches of `batch` samples, the learning rate halved
// after each quarter of the steps (DeepSDF halves it every 500 of its 2001
// epochs). The field is then evaluated on resolution^3 points spanning [-1, 1]^3
// (DeepSDF's grid: origin at the (-1, -1, -1) corner, spacing 2 / (resolution - 1)),
// its border points taken as outside so the mesh is closed, and marched.
//
// Deterministic: the same seed, cloud, options and thread count give the same mesh.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "geograd/recon/remesh.h"

namespace geograd::recon {

enum class NeuralField { SignedDistance, Occupancy };

struct NeuralSurfaceOptions {
  int steps = 1000;
  int64_t batch = 16384;     // DeepSDF's samples per scene and batch
  int64_t width = 0;         // hidden width; 0: the reference's (SDF 512, occupancy 256)
  int resolution = 128;      // grid points per axis, >= 8
  int64_t samples = 250000;  // drawn once, before fitting
  double lr = 5e-4;          // DeepSDF's decoder learning rate
  uint64_t seed = 0;
  // Called with a line of progress (step, loss, time, ETA) about 20 times, and after
  // the grid is evaluated; may be empty.
  std::function<void(const std::string&)> progress;
};

struct NeuralSurfaceResult {
  std::vector<double> vertices;    // V x 3, in the cloud's coordinates
  std::vector<int32_t> faces;      // F x 3
  double loss = 0;                 // mean over the last 5% of the steps
  int64_t parameters = 0;
  int64_t samples = 0;
  double voxel = 0;                // the grid's spacing in the cloud's coordinates
  std::vector<RemeshStage> stages; // "samples", "fit", "field", "marching_cubes"
};

const std::string& neural_field_name(NeuralField field);  // "sdf", "occupancy"

// xyz, normals: N x 3, normals oriented outwards. Errors (geograd::Error naming
// `source`): options out of range, sizes that disagree, fewer than 10 points, all
// points at one position, a field with no level set in the grid.
NeuralSurfaceResult fit_neural_surface(NeuralField field, const std::vector<double>& xyz,
                                       const std::vector<double>& normals, const NeuralSurfaceOptions& options,
                                       const std::string& source);

}  // namespace geograd::recon
