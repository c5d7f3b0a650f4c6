// recon::remesh (Isotropic and Dsr) on real meshes and on inputs that need repair:
// the result is manifold, closed where the input was, near the vertex budget, close
// to the input, and better shaped than it.
#include "geograd/recon/remesh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "geograd/core/error.h"
#include "geograd/recon/mesh_compare.h"
#include "geograd/recon/size_field.h"
#include "recon/test_meshes.h"

namespace {

using namespace geograd;
using namespace geograd::testing;
using recon::RemeshOptions;
using recon::RemeshResult;

const std::string kLibigl = std::string(GEOGRAD_SHARED_DATA) + "/libigl-tutorial-data/";

io::TriangleSoup result_mesh(const RemeshResult& r) { return soup(r.vertices, r.faces, "remeshed"); }

RemeshOptions budget(int64_t n, recon::RemeshMethod method = recon::RemeshMethod::Isotropic) {
  RemeshOptions o;
  o.target_vertices = n;
  o.method = method;
  return o;
}

// The checks every real mesh must pass at a budget of n vertices (within
// `budget_share` of it), with more than `good_angles` of its angles in [30, 90]
// (and more than the input); returns the result.
RemeshResult expect_good_remesh(const std::string& file, const RemeshOptions& options, double hausdorff = 0.01,
                                double good_angles = 0, double budget_share = 0.1) {
  SCOPED_TRACE(file);
  if (!std::filesystem::exists(kLibigl + file)) {
    [] { GTEST_SKIP() << "shared data not found under " << GEOGRAD_SHARED_DATA; }();  // GTEST_SKIP returns void
    return {};
  }
  const io::TriangleSoup input = io::read_mesh(kLibigl + file);
  const RemeshResult r = recon::remesh(input, options);
  const int64_t n = options.target_vertices;
  const io::TriangleSoup out = result_mesh(r);
  recon::CompareOptions co;
  co.samples = 20000;
  const recon::MeshComparison c = recon::compare_meshes(input, out, co);
  EXPECT_TRUE(c.b.manifold());
  EXPECT_EQ(c.b.closed(), c.a.closed());
  EXPECT_EQ(c.b.components, c.a.components);
  EXPECT_EQ(c.b.genus, c.a.genus);
  EXPECT_EQ(c.b.degenerate_faces, 0);
  EXPECT_EQ(c.b.self_intersections, 0);
  EXPECT_NEAR(static_cast<double>(r.num_vertices()), static_cast<double>(n), budget_share * n) << r.passes << " passes";
  EXPECT_LT(c.hausdorff, hausdorff * recon::bbox_diagonal(input));
  EXPECT_GT(c.b.angles_30_90, c.a.angles_30_90);
  EXPECT_GT(c.b.angles_30_90, good_angles);
  EXPECT_GT(c.normal_consistency, 0.95);
  const bool dsr = options.method == recon::RemeshMethod::Dsr;
  const bool curvature = options.adaptive || options.align_curvature;
  const size_t stages = (dsr ? 5u : 4u) + (curvature ? 1u : 0u);
  EXPECT_EQ(r.stages.size(), stages);
  if (r.stages.size() == stages) EXPECT_EQ(r.stages[curvature ? 3 : 2].name, dsr ? "optimisation" : "remesh");
  return r;
}

// fandisk (7229 vertices of CAD tessellation, already 99.2% of its angles in [30, 90]) at a
// finer budget; at 3000 its sharp features cost it that share (docs/results.md).
TEST(Remesh, FandiskKeepsItsShapeAtTheVertexBudget) { expect_good_remesh("fandisk.off", budget(10000)); }

TEST(Remesh, BunnyKeepsItsShapeAtTheVertexBudget) { expect_good_remesh("bunny.off", budget(5000)); }

// The differentiable remesher, shortened to 100 steps per chart: the same checks
// (the sampled Hausdorff bound a little looser: its boundaries are resampled
// polylines of the input's chart cuts, not projected), and since its clean-up pass
// (recon/mesh_relax.h) within 3% of the budget and 98% of the angles in [30, 90]
// (measured: 2,000 vertices, 0.99).
TEST(Remesh, DsrKeepsTheBunnysShapeAtTheVertexBudget) {
  RemeshOptions o = budget(2000, recon::RemeshMethod::Dsr);
  o.steps = 100;
  expect_good_remesh("bunny.off", o, 0.015, 0.98, 0.03);
}

// Cheburashka at 2,000 vertices with the default 300 steps once came out non-manifold:
// two charts beside a nearly straight curve both filled the ear of three of its
// samples, folded onto each other (dsr now drops such pairs and says so). Its
// angles: 0.98 in [30, 90] measured (0.90 without the clean-up pass).
TEST(Remesh, DsrKeepsCheburashkaManifoldWhereChartsFoldAnEar) {
  expect_good_remesh("cheburashka.off", budget(2000, recon::RemeshMethod::Dsr), 0.03, 0.97, 0.03);
}

// The mean length of the edges at the output vertices nearest to input vertices of
// the lowest quarter of `scale`, over that at those of the highest quarter.
double short_over_long_edges(const RemeshResult& r, const io::TriangleSoup& input, const std::vector<double>& scale) {
  std::vector<double> sorted = scale;
  std::sort(sorted.begin(), sorted.end());
  const double q1 = sorted[sorted.size() / 4], q3 = sorted[3 * sorted.size() / 4];
  std::vector<double> length(static_cast<size_t>(r.num_vertices()), 0.0), count(length.size(), 0.0);
  for (size_t f = 0; f < r.faces.size(); f += 3)
    for (int k = 0; k < 3; ++k) {
      const int32_t a = r.faces[f + k], b = r.faces[f + (k + 1) % 3];
      double d = 0;
      for (int c = 0; c < 3; ++c) d += std::pow(r.vertices[3 * a + c] - r.vertices[3 * b + c], 2);
      for (int32_t v : {a, b}) length[v] += std::sqrt(d), count[v] += 1;
    }
  double low = 0, n_low = 0, high = 0, n_high = 0;
  for (int64_t v = 0; v < r.num_vertices(); ++v) {
    int64_t nearest = 0;
    double best = INFINITY;
    for (int64_t u = 0; u < input.num_vertices(); ++u) {
      double d = 0;
      for (int c = 0; c < 3; ++c) d += std::pow(r.vertices[3 * v + c] - input.vertices[3 * u + c], 2);
      if (d < best) best = d, nearest = u;
    }
    if (scale[nearest] <= q1) low += length[v] / count[v], ++n_low;
    if (scale[nearest] >= q3) high += length[v] / count[v], ++n_high;
  }
  return (low / n_low) / (high / n_high);
}

// dsr's two curvature options on the bunny at 2,000 vertices (100 steps per chart):
// --adaptive shortens the edges where the size field asks for it (the uniform
// remesh does not) and still meets the budget; --align curvature turns edges
// towards the principal directions (measured: 16.6 -> 14.0 degrees; isotropic
// remeshing 15 on this input).
TEST(Remesh, DsrAdaptiveFollowsTheSizeFieldAndAlignedTheDirections) {
  if (!std::filesystem::exists(kLibigl + "bunny.off")) GTEST_SKIP() << "shared data not found";
  const io::TriangleSoup input = io::read_mesh(kLibigl + "bunny.off");
  const std::vector<double> scale = recon::curvature_edge_scale(input, recon::principal_curvatures(input));
  RemeshOptions o = budget(2000, recon::RemeshMethod::Dsr);
  o.steps = 100;
  const RemeshResult uniform = recon::remesh(input, o);
  o.adaptive = true;
  const RemeshResult adaptive = expect_good_remesh("bunny.off", o, 0.015);
  EXPECT_GT(short_over_long_edges(uniform, input, scale), 0.9);
  EXPECT_LT(short_over_long_edges(adaptive, input, scale), 0.75);

  o.adaptive = false, o.align_curvature = true;
  const RemeshResult aligned = recon::remesh(input, o);
  recon::CompareOptions co;
  co.samples = 1000;
  const double uniform_angle = recon::compare_meshes(input, result_mesh(uniform), co).alignment_b.angle_deg;
  const double aligned_angle = recon::compare_meshes(input, result_mesh(aligned), co).alignment_b.angle_deg;
  EXPECT_LT(aligned_angle, uniform_angle - 1.5);
  EXPECT_TRUE(recon::mesh_quality(result_mesh(aligned)).manifold());
}

TEST(Remesh, TargetEdgeSetsTheEdgeLength) {
  const io::TriangleSoup sphere = icosphere(3);  // edges about 0.16
  RemeshOptions o;
  o.target_edge = 0.1;
  const RemeshResult r = recon::remesh(sphere, o);
  EXPECT_EQ(r.passes, 1);
  EXPECT_EQ(r.target_edge, 0.1);
  double sum = 0;
  int64_t n = 0;
  for (int64_t f = 0; f < r.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int32_t a = r.faces[3 * f + k], b = r.faces[3 * f + (k + 1) % 3];
      double d2 = 0;
      for (int i = 0; i < 3; ++i) d2 += std::pow(r.vertices[3 * a + i] - r.vertices[3 * b + i], 2);
      sum += std::sqrt(d2);
      ++n;
    }
  EXPECT_NEAR(sum / n, 0.1, 0.02);
  EXPECT_TRUE(r.warnings.empty());
}

TEST(Remesh, RepairsWhatItCanAndSaysSo) {
  // A sphere with a duplicate face, and a second component.
  io::TriangleSoup m = concat(icosphere(2), tetrahedron(3));
  m.faces.insert(m.faces.end(), m.faces.begin(), m.faces.begin() + 3);  // face 0 again
  const RemeshResult r = recon::remesh(m, budget(300));
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings.front().find("dropped 1 repeated faces"), std::string::npos) << r.warnings.front();
  const recon::MeshQuality q = recon::mesh_quality(result_mesh(r));
  EXPECT_TRUE(q.manifold());
  EXPECT_EQ(q.components, 2);
}

TEST(Remesh, NonManifoldInputIsSplitApartAndRemeshed) {
  // Two tetrahedra sharing one vertex: CGAL gets them as two components.
  io::TriangleSoup m = concat(tetrahedron(0), tetrahedron(-1));
  for (int32_t& v : m.faces)
    if (v == 5) v = 0;
  const RemeshResult r = recon::remesh(m, budget(200));
  bool split = false;
  for (const std::string& w : r.warnings) split = split || w.find("split 1 vertices apart") != std::string::npos;
  EXPECT_TRUE(split) << ::testing::PrintToString(r.warnings);
  EXPECT_TRUE(recon::mesh_quality(result_mesh(r)).manifold());
}

TEST(Remesh, BadOptionsAndMeshesWithoutAreaAreErrors) {
  const io::TriangleSoup m = box(0, 1);
  RemeshOptions both = budget(100);
  both.target_edge = 0.1;
  EXPECT_THROW(recon::remesh(m, both), Error);
  EXPECT_THROW(recon::remesh(m, budget(-1)), Error);
  RemeshOptions steps;
  steps.steps = -1;
  EXPECT_THROW(recon::remesh(m, steps), Error);
  RemeshOptions adaptive;
  adaptive.adaptive = true;
  EXPECT_THROW(recon::remesh(m, adaptive), Error);  // isotropic is uniform
  RemeshOptions aligned;
  aligned.align_curvature = true;
  EXPECT_THROW(recon::remesh(m, aligned), Error);
  EXPECT_THROW(recon::remesh(soup({0, 0, 0, 1, 0, 0, 2, 0, 0}, {0, 1, 2}, "line"), {}), Error);
}

TEST(Remesh, MethodNamesAreOneList) {
  ASSERT_FALSE(recon::remesh_methods().empty());
  EXPECT_EQ(recon::remesh_methods().front().first, "isotropic");
  EXPECT_EQ(recon::remesh_method_name(recon::RemeshMethod::Isotropic), "isotropic");
  EXPECT_EQ(recon::remesh_method_name(recon::RemeshMethod::Dsr), "dsr");
}

}  // namespace
