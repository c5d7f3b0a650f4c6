#pragma once
// MeshCNN's 5 input features per edge, channels-last (E, 5):
//   [dihedral, angle_min, angle_max, ratio_min, ratio_max]
// from the edge points (v0, v1, v2, v3) of geograd/mesh/edge_table.h:
//   dihedral = pi - acos(clip(n1 . n2)),  n1 = N((v2 - v0) x (v1 - v0)),
//                                          n2 = N((v3 - v1) x (v0 - v1))
//   angles   = acos(clip(N(v0 - v2) . N(v1 - v2))), acos(clip(N(v1 - v3) . N(v0 - v3))), sorted
//   ratios   = height of apex v2 over base v0v1, and of v3 over v1v0, each over the
//              base length, sorted
// FeatureMode::Parity is the reference's formulas (its output agrees to ~1e-13,
// tests/mesh/reference_golden_test.cpp): N(u) = u / (|u| + 0.1) (the epsilon is
// added, not clamped, so features depend on the mesh's scale: on unit-size
// meshes the dihedral is nearly constant), and the projection length in the
// ratio is divided by |b - a| + 0.1.
// FeatureMode::Exact uses the true quantities (epsilon 0). A zero vector stays
// zero instead of being divided (so a degenerate side reads as pi/2 for the
// angles and the dihedral), and a zero-length base gives ratio 0.
// The mode is stored in checkpoints by its integer value: keep the numbering.
#include <cstdint>
#include <string>
#include <vector>

#include "geograd/mesh/edge_mesh.h"

namespace geograd::mesh {

enum class FeatureMode : int32_t { Parity = 0, Exact = 1 };

inline constexpr int kEdgeFeatureChannels = 5;
inline constexpr double kParityEpsilon = 0.1;

const char* feature_mode_name(FeatureMode mode);  // "parity", "exact"
// Inverse of feature_mode_name; throws geograd::Error on anything else.
FeatureMode parse_feature_mode(const std::string& name);

// points: E x 4 from edge_points(mesh). Returns E x 5 (row e = edge e).
std::vector<double> edge_angles_and_ratios(const EdgeMesh& mesh, const std::vector<int32_t>& points, FeatureMode mode);

// Only channel 0 (what slide_verts thresholds), E values.
std::vector<double> dihedral_angles(const EdgeMesh& mesh, const std::vector<int32_t>& points, FeatureMode mode);

}  // namespace geograd::mesh
