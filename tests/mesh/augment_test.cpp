// MeshCNN's augmentations: the reference's rules and the invariants they keep.
#include <algorithm>
#include <cmath>
#include <set>

#include "geograd/io/mesh_io.h"
#include "geograd/mesh/augment.h"
#include "geograd/mesh/edge_table.h"
#include "geograd/mesh/meshcnn_prepare.h"
#include "mesh/mesh_fixtures.h"

namespace geograd::mesh {
namespace {

using geograd::testing::mesh_fixture;
using geograd::testing::shared_dataset;

// A flat n x n grid of unit squares in z = 0, each split by the diagonal (i,j)-(i+1,j+1).
io::TriangleSoup flat_grid(int n) {
  io::TriangleSoup s;
  s.source = "grid";
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) s.vertices.insert(s.vertices.end(), {double(i), double(j), 0.0});
  }
  auto id = [n](int i, int j) { return j * (n + 1) + i; };
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      s.faces.insert(s.faces.end(), {id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      s.faces.insert(s.faces.end(), {id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  return s;
}

std::set<std::pair<int32_t, int32_t>> edge_set(const std::vector<int32_t>& faces) {
  std::set<std::pair<int32_t, int32_t>> out;
  for (size_t f = 0; f < faces.size(); f += 3) {
    for (int i = 0; i < 3; ++i) {
      const int32_t a = faces[f + i], b = faces[f + (i + 1) % 3];
      out.insert({std::min(a, b), std::max(a, b)});
    }
  }
  return out;
}

// What flip_edges must keep: consistent orientation (the filter drops nothing),
// no degenerate face, the same edge count and boundary, a valid gemm table.
void expect_still_manifold(const std::vector<double>& vs, const std::vector<int32_t>& before,
                           const std::vector<int32_t>& after) {
  const FaceFilter f = remove_non_manifolds(vs, after);
  EXPECT_TRUE(f.dropped_zero_area.empty());
  EXPECT_TRUE(f.dropped_reused_half_edge.empty());
  const EdgeMesh a = build_edge_mesh("before", vs, before), b = build_edge_mesh("after", vs, after);
  EXPECT_EQ(a.num_edges(), b.num_edges());
  auto boundary = [](const EdgeMesh& m) {
    int64_t n = 0;
    for (int64_t e = 0; e < m.num_edges(); ++e) n += m.gemm[4 * e + 2] < 0;
    return n;
  };
  EXPECT_EQ(boundary(a), boundary(b));
  for (int64_t e = 0; e < b.num_edges(); ++e) {
    for (int k = 0; k < 4; ++k) {
      const int32_t nb = b.gemm[4 * e + k];
      if (nb >= 0) {
        ASSERT_EQ(b.gemm[4 * nb + b.sides[4 * e + k]], e);
      }
    }
  }
}

TEST(Augment, ScaleVertsDrawsOneNormalPerAxis) {
  io::TriangleSoup s = io::read_mesh(mesh_fixture("tetrahedron.obj"));
  std::vector<double> v = s.vertices;
  Rng rng(7), same(7);
  scale_verts(v, rng);
  const double sx = same.normal(1, 0.1), sy = same.normal(1, 0.1), sz = same.normal(1, 0.1);
  for (size_t i = 0; i < v.size(); i += 3) {
    EXPECT_EQ(v[i], s.vertices[i] * sx);
    EXPECT_EQ(v[i + 1], s.vertices[i + 1] * sy);
    EXPECT_EQ(v[i + 2], s.vertices[i + 2] * sz);
  }
  // N(1, 0.1) in distribution.
  double sum = 0, sq = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    std::vector<double> one = {1, 1, 1};
    scale_verts(one, rng);
    sum += one[0];
    sq += one[0] * one[0];
  }
  EXPECT_NEAR(sum / n, 1.0, 0.005);
  EXPECT_NEAR(std::sqrt(sq / n - (sum / n) * (sum / n)), 0.1, 0.005);
}

TEST(Augment, FlipTurnsAFlatDiagonal) {
  // Unit square (0,0) (1,0) (1,1) (0,1) split by 0-2; the only interior edge flips to 1-3.
  const std::vector<double> vs = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  std::vector<int32_t> faces = {0, 1, 2, 0, 2, 3};
  Rng rng(1);
  EXPECT_EQ(flip_edges(vs, faces, 1.0, rng), 1);
  // Each face keeps its slot and orientation: face 0 gives up corner 0, face 1 corner 2.
  EXPECT_EQ(faces, (std::vector<int32_t>{3, 1, 2, 0, 1, 3}));
  expect_still_manifold(vs, {0, 1, 2, 0, 2, 3}, faces);
}

TEST(Augment, FlipRefusesAnExistingDiagonalAndZeroArea) {
  // A square fan around centre 4 (off both diagonals, or every flip would make
  // a flat face): after any one flip the other three would create an edge that
  // exists, so exactly one flip happens for every seed.
  const std::vector<double> vs = {0, 0, 0, 2, 0, 0, 2, 2, 0, 0, 2, 0, 1, 0.6, 0};
  for (uint64_t seed = 0; seed < 20; ++seed) {
    std::vector<int32_t> faces = {4, 0, 1, 4, 1, 2, 4, 2, 3, 4, 3, 0};
    Rng rng(seed);
    EXPECT_EQ(flip_edges(vs, faces, 1.0, rng), 1) << "seed " << seed;
    expect_still_manifold(vs, {4, 0, 1, 4, 1, 2, 4, 2, 3, 4, 3, 0}, faces);
  }
  // Flat pair whose other diagonal 1-3 passes through vertex 0: face (0, 1, 3) would be flat.
  const std::vector<double> line = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0};
  std::vector<int32_t> faces = {0, 1, 2, 0, 3, 1};
  Rng rng(3);
  EXPECT_EQ(flip_edges(line, faces, 1.0, rng), 0);
  // Nothing on a tetrahedron is flat enough (dihedrals pi/2 and 0.96 < 2.7).
  io::TriangleSoup tet = io::read_mesh(mesh_fixture("tetrahedron.obj"));
  EXPECT_EQ(flip_edges(tet.vertices, tet.faces, 1.0, rng), 0);
}

TEST(Augment, FlipKeepsDatasetMeshesManifoldAndFlipsAboutTheTarget) {
  const std::string shrec = shared_dataset("shrec_16");
  if (shrec.empty()) GTEST_SKIP() << "shared data not found under " << GEOGRAD_SHARED_DATA;
  int64_t flipped = 0, edges = 0;
  for (const char* name : {"/alien/train/T133.obj", "/camel/train/T187.obj", "/hand/test/T150.obj"}) {
    if (!std::filesystem::exists(shrec + name)) continue;
    io::TriangleSoup s = io::read_mesh(shrec + name);
    const FaceFilter kept = remove_non_manifolds(s.vertices, s.faces);
    std::vector<int32_t> faces = kept.faces;
    Rng rng(11);
    const int64_t n = flip_edges(s.vertices, faces, 0.2, rng);
    const int64_t ne = build_edge_mesh(name, s.vertices, kept.faces).num_edges();
    EXPECT_LE(n, static_cast<int64_t>(0.2 * ne));
    expect_still_manifold(s.vertices, kept.faces, faces);
    // Every flip removed one edge and added a new one.
    const auto before = edge_set(kept.faces), after = edge_set(faces);
    int64_t added = 0;
    for (const auto& e : after) added += !before.count(e);
    EXPECT_GT(added, 0);
    EXPECT_LE(added, n);
    flipped += n;
    edges += ne;
  }
  if (edges == 0) GTEST_SKIP() << "the sample SHREC meshes are missing";
  // The research note measured ~20% of SHREC edges flipped at p = 0.2 (the cap).
  EXPECT_GT(static_cast<double>(flipped) / static_cast<double>(edges), 0.15);
}

TEST(Augment, SlideMovesOnlyFlatInteriorVerticesAlongAnEdge) {
  io::TriangleSoup grid = flat_grid(6);
  FaceFilter kept = remove_non_manifolds(grid.vertices, grid.faces);
  EdgeMesh m = build_edge_mesh(grid.source, grid.vertices, kept.faces);
  const EdgeMesh before = m;
  const std::vector<int32_t> points = edge_points(m);
  Rng rng(5);
  // Exact mode: interior edges read pi, boundary edges 0, so the 25 interior vertices may move.
  const int64_t moved = slide_verts(m, points, 0.3, FeatureMode::Exact, rng);
  EXPECT_EQ(moved, static_cast<int64_t>(0.3 * 49));
  EXPECT_EQ(m.edges, before.edges);
  EXPECT_EQ(m.gemm, before.gemm);
  EXPECT_EQ(m.sides, before.sides);
  EXPECT_EQ(m.faces, before.faces);
  const VertexEdges ve = vertex_edges(before);
  int64_t changed = 0;
  for (int64_t v = 0; v < m.num_vertices(); ++v) {
    const double* old = &before.vertices[3 * v];
    const double* now = &m.vertices[3 * v];
    if (old[0] == now[0] && old[1] == now[1] && old[2] == now[2]) continue;
    ++changed;
    EXPECT_TRUE(old[0] > 0 && old[0] < 6 && old[1] > 0 && old[1] < 6) << "boundary vertex " << v << " moved";
    EXPECT_EQ(now[2], 0.0);
    // new = old + t (w - old), t in [0.2, 0.5], w a neighbour's position then (before or after its own move).
    bool found = false;
    for (int32_t i = ve.offsets[v]; i < ve.offsets[v + 1] && !found; ++i) {
      const int32_t e = ve.edges[i];
      const int32_t w = before.edges[2 * e] == v ? before.edges[2 * e + 1] : before.edges[2 * e];
      const EdgeMesh* const states[] = {&before, &m};
      for (const EdgeMesh* when : states) {
        const double* p = &when->vertices[3 * w];
        const double dx = p[0] - old[0], dy = p[1] - old[1];
        const double t = std::abs(dx) > std::abs(dy) ? (now[0] - old[0]) / dx : (now[1] - old[1]) / dy;
        if (t >= 0.2 - 1e-12 && t <= 0.5 + 1e-12 && std::abs(old[0] + t * dx - now[0]) < 1e-12 &&
            std::abs(old[1] + t * dy - now[1]) < 1e-12) {
          found = true;
        }
      }
    }
    EXPECT_TRUE(found) << "vertex " << v << " did not move along one of its edges";
  }
  EXPECT_EQ(changed, moved);
}

TEST(Augment, SlideIsDeterministicPerSeedAndSkipsIsolatedVertices) {
  io::TriangleSoup grid = flat_grid(5);
  const EdgeMesh base = build_edge_mesh(grid.source, grid.vertices, grid.faces);
  const std::vector<int32_t> points = edge_points(base);
  auto run = [&](uint64_t seed) {
    EdgeMesh m = base;
    Rng rng(seed);
    slide_verts(m, points, 0.2, FeatureMode::Exact, rng);
    return m.vertices;
  };
  EXPECT_EQ(run(3), run(3));
  EXPECT_NE(run(3), run(4));

  // The reference crashes on a vertex in no edge (min() of an empty list); we skip it.
  io::TriangleSoup iso = flat_grid(3);
  iso.vertices.insert(iso.vertices.end(), {9.0, 9.0, 9.0});
  EdgeMesh m = build_edge_mesh(iso.source, iso.vertices, iso.faces);
  for (uint64_t seed = 0; seed < 10; ++seed) {
    EdgeMesh copy = m;
    Rng rng(seed);
    EXPECT_EQ(slide_verts(copy, edge_points(copy), 1.0, FeatureMode::Exact, rng), 4);  // the 4 interior vertices
    EXPECT_EQ(std::vector<double>(copy.vertices.end() - 3, copy.vertices.end()), (std::vector<double>{9, 9, 9}));
  }
}

TEST(Augment, ParitySlideIsANoOpAtUnitScaleButNotAtLargeScale) {
  const std::string shrec = shared_dataset("shrec_16"), aliens = shared_dataset("coseg_aliens");
  if (shrec.empty() || aliens.empty()) GTEST_SKIP() << "shared data not found under " << GEOGRAD_SHARED_DATA;
  PrepareOptions slide;
  slide.augment.slide_verts = 0.2;
  Rng rng(9);
  // SHREC (unit size): the epsilon-biased dihedral never exceeds 2.65 (research note: 0% moved).
  const PreparedMesh unit = prepare_mesh(shrec + "/alien/train/T133.obj", slide, &rng);
  EXPECT_EQ(unit.slid_vertices, 0);
  slide.mode = FeatureMode::Exact;
  EXPECT_GT(prepare_mesh(shrec + "/alien/train/T133.obj", slide, &rng).slid_vertices, 0);
  // COSEG aliens (size ~66): parity slides some vertices (research note: ~5-10%).
  slide.mode = FeatureMode::Parity;
  const io::TriangleSoup first = io::read_mesh(geograd::testing::first_file(aliens + "/train"));
  const PreparedMesh big = prepare_mesh(first, slide, &rng);
  EXPECT_GT(big.slid_vertices, 0);
  EXPECT_LE(big.slid_vertices, static_cast<int64_t>(0.2 * static_cast<double>(big.mesh.num_vertices())));
}

TEST(Augment, PrepareNeedsAGeneratorForAugmentation) {
  PrepareOptions flip;
  flip.augment.flip_edges = 0.2;
  geograd::testing::expect_error<Error>([&] { prepare_mesh(mesh_fixture("tetrahedron.obj"), flip); },
                                        {"tetrahedron.obj", "augmentation needs a random generator"});
}

}  // namespace
}  // namespace geograd::mesh
