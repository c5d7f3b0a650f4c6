// MeshCNN's 5 edge features against values derived by hand, in both modes.
#include <cmath>

#include "geograd/io/mesh_io.h"
#include "geograd/mesh/edge_features.h"
#include "geograd/mesh/edge_table.h"
#include "mesh/mesh_fixtures.h"

namespace geograd::mesh {
namespace {

using geograd::testing::mesh_fixture;
constexpr double kPi = 3.14159265358979323846;

EdgeMesh load(const std::string& name, double scale = 1.0) {
  io::TriangleSoup s = io::read_mesh(mesh_fixture(name));
  for (double& x : s.vertices) x *= scale;
  FaceFilter kept = remove_non_manifolds(s.vertices, s.faces);
  return build_edge_mesh(s.source, std::move(s.vertices), std::move(kept.faces));
}

std::vector<double> features(const EdgeMesh& m, FeatureMode mode) {
  return edge_angles_and_ratios(m, edge_points(m), mode);
}

void expect_row(const std::vector<double>& f, int e, const std::vector<double>& want, double tol = 1e-14) {
  for (int c = 0; c < 5; ++c) EXPECT_NEAR(f[5 * e + c], want[c], tol) << "edge " << e << " channel " << c;
}

// strip.obj: unit right triangles in z = 0. Edge 1 is the diagonal 1-2 of the
// unit square (0, 1, 3, 2); edge 0 is the boundary edge 0-1 with apex 2.
TEST(EdgeFeatures, ExactModeIsTheTrueGeometry) {
  const std::vector<double> f = features(load("strip.obj"), FeatureMode::Exact);
  // Flat interior edge; right angles at both apexes; height 1/sqrt2 over base sqrt2.
  expect_row(f, 1, {kPi, kPi / 2, kPi / 2, 0.5, 0.5});
  // A boundary edge is folded onto its own face: dihedral 0; 45-degree apex; height 1 over base 1.
  expect_row(f, 0, {0.0, kPi / 4, kPi / 4, 1.0, 1.0});
}

TEST(EdgeFeatures, ExactDihedralIsTheInteriorAngleOfAConvexMesh) {
  const std::vector<double> f = features(load("tetrahedron.obj"), FeatureMode::Exact);
  EXPECT_NEAR(f[5 * 0], kPi / 2, 1e-14);                    // 01: planes z = 0 and y = 0
  EXPECT_NEAR(f[5 * 1], std::acos(1 / std::sqrt(3.0)), 1e-14);  // 12: z = 0 and x + y + z = 1
}

TEST(EdgeFeatures, ParityModeAddsEpsilonToEveryNorm) {
  const std::vector<double> f = features(load("strip.obj"), FeatureMode::Parity);
  const double eps = 0.1, r2 = std::sqrt(2.0);
  // Edge 1: unit normals shrink to 1/1.1; apex vectors are orthogonal whatever
  // their scale; the projection length is divided by sqrt2 + eps, so the foot
  // sits at s = 1 / (2 + eps sqrt2) along the base from either end.
  const double s = 1 / (2 + eps * r2);
  const double ratio = std::sqrt(s * s + (1 - s) * (1 - s)) / r2;
  expect_row(f, 1, {kPi - std::acos(1 / 1.21), kPi / 2, kPi / 2, ratio, ratio});
  // Edge 0 (boundary): opposite normals of length 1/1.1; apex vectors of lengths
  // sqrt2 and 1; on one side the foot moves by 1/1.1 of the base, on the other
  // the projection is 0.
  const double angle = std::acos(1 / ((r2 + eps) * (1 + eps)));
  const double off = 1 - 1 / (1 + eps);
  expect_row(f, 0, {std::acos(1 / 1.21), angle, angle, 1.0, std::sqrt(off * off + 1)});
}

TEST(EdgeFeatures, ExactIsScaleInvariantParityIsNot) {
  // Tolerances allow for acos near +-1 (flat and folded edges), where a rounding
  // error d in the cosine moves the angle by sqrt(2 d).
  for (const char* name : {"tetrahedron.obj", "strip.obj"}) {
    const std::vector<double> exact = features(load(name), FeatureMode::Exact);
    const std::vector<double> big = features(load(name, 1000.0), FeatureMode::Exact);
    const std::vector<double> tiny = features(load(name, 1e-3), FeatureMode::Exact);
    const std::vector<double> parity_big = features(load(name, 1e6), FeatureMode::Parity);
    const std::vector<double> parity_small = features(load(name, 0.01), FeatureMode::Parity);
    for (size_t i = 0; i < exact.size(); ++i) {
      EXPECT_NEAR(big[i], exact[i], 1e-7) << name << " " << i;
      EXPECT_NEAR(tiny[i], exact[i], 1e-7) << name << " " << i;
      EXPECT_NEAR(parity_big[i], exact[i], 1e-5) << name << " " << i;  // epsilon negligible at scale 1e6
    }
    // At scale 0.01 the normals all but vanish: every dihedral reads ~pi/2.
    for (size_t e = 0; e < exact.size() / 5; ++e) EXPECT_NEAR(parity_small[5 * e], kPi / 2, 1e-3) << name;
  }
}

TEST(EdgeFeatures, RigidMotionsChangeNeitherMode) {
  // A SHREC mesh, turned by 0.7 rad about (1, 2, 3) and moved: every feature of both
  // modes is a function of lengths and angles, so none may change (what lets MeshCNN
  // ignore the orientation of meshes such as human_seg's).
  io::TriangleSoup s = io::read_mesh(std::string(GEOGRAD_REPO_DATA) + "/shrec_16_mini/alien/test/T124.obj");
  FaceFilter kept = remove_non_manifolds(s.vertices, s.faces);
  const EdgeMesh m = build_edge_mesh(s.source, s.vertices, kept.faces);
  const double n = std::sqrt(14.0), u[3] = {1 / n, 2 / n, 3 / n}, c = std::cos(0.7), sn = std::sin(0.7);
  double R[3][3];  // Rodrigues
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R[i][j] = (i == j ? c : 0) + (1 - c) * u[i] * u[j];
  R[0][1] -= sn * u[2], R[0][2] += sn * u[1], R[1][0] += sn * u[2], R[1][2] -= sn * u[0], R[2][0] -= sn * u[1],
      R[2][1] += sn * u[0];
  std::vector<double> moved(s.vertices.size());
  const double t[3] = {5, -3, 2};
  for (size_t v = 0; v < moved.size(); v += 3)
    for (int i = 0; i < 3; ++i)
      moved[v + i] = R[i][0] * s.vertices[v] + R[i][1] * s.vertices[v + 1] + R[i][2] * s.vertices[v + 2] + t[i];
  const EdgeMesh m2 = build_edge_mesh(s.source, moved, kept.faces);
  for (FeatureMode mode : {FeatureMode::Parity, FeatureMode::Exact}) {
    const std::vector<double> a = features(m, mode), b = features(m2, mode);
    ASSERT_EQ(a.size(), b.size());
    for (size_t i = 0; i < a.size(); ++i) ASSERT_NEAR(a[i], b[i], 1e-6) << feature_mode_name(mode) << " " << i;
  }
}

TEST(EdgeFeatures, ChannelsAreSortedPairs) {
  io::TriangleSoup s = io::read_mesh(mesh_fixture("tetrahedron.obj"));
  s.vertices[3 * 3 + 2] = 2.5;  // stretch the apex so faces differ
  s.vertices[3 * 1 + 1] = 0.3;
  EdgeMesh m = build_edge_mesh(s.source, s.vertices, s.faces);
  for (FeatureMode mode : {FeatureMode::Parity, FeatureMode::Exact}) {
    const std::vector<double> f = features(m, mode);
    for (int64_t e = 0; e < m.num_edges(); ++e) {
      EXPECT_LE(f[5 * e + 1], f[5 * e + 2]);
      EXPECT_LE(f[5 * e + 3], f[5 * e + 4]);
      EXPECT_EQ(f[5 * e], dihedral_angles(m, edge_points(m), mode)[e]);
    }
  }
}

TEST(EdgeFeatures, ModeNamesRoundTrip) {
  for (FeatureMode m : {FeatureMode::Parity, FeatureMode::Exact}) EXPECT_EQ(parse_feature_mode(feature_mode_name(m)), m);
  EXPECT_EQ(static_cast<int32_t>(FeatureMode::Parity), 0);  // stored in checkpoints
  EXPECT_EQ(static_cast<int32_t>(FeatureMode::Exact), 1);
  geograd::testing::expect_error<Error>([] { parse_feature_mode("fast"); }, {"unknown edge feature mode 'fast'"});
}

TEST(EdgeFeatures, WrongPointCountIsAShapeError) {
  const EdgeMesh m = load("tetrahedron.obj");
  geograd::testing::expect_error<ShapeError>([&] { edge_angles_and_ratios(m, {0, 1, 2, 3}, FeatureMode::Exact); },
                                             {"tetrahedron.obj", "6 x 4 edge points"});
}

}  // namespace
}  // namespace geograd::mesh
