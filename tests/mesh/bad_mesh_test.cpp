// Bad meshes through the whole preparation: each gives its documented error or
// warning, never a crash; and no file of the shared MeshCNN datasets fails.
#include <chrono>
#include <cstdio>

#include "geograd/core/parallel.h"
#include "geograd/mesh/edge_table.h"
#include "geograd/mesh/meshcnn_prepare.h"
#include "mesh/mesh_fixtures.h"

namespace geograd::mesh {
namespace {

using geograd::testing::expect_error;
using geograd::testing::mesh_fixture;
using geograd::testing::shared_dataset;

bool has_warning(const PreparedMesh& p, const std::string& part) {
  for (const std::string& w : p.warnings) {
    if (w.find(part) != std::string::npos) return true;
  }
  return false;
}

TEST(BadMesh, UnreadableFilesAreIoErrors) {
  const std::pair<const char*, const char*> cases[] = {
      {"empty.obj", "is empty"},
      {"truncated.obj", "truncated"},
      {"nan_vertex.obj", "NaN or infinite"},
      {"index_out_of_range.obj", "out of range"},
      {"quad.obj", "has 4 corners; MeshCNN needs triangles"},
  };
  for (const auto& [file, message] : cases) {
    expect_error<IoError>([&] { prepare_mesh(mesh_fixture(file)); }, {file, message});
  }
}

TEST(BadMesh, RepairsTheReferenceMakesAreWarnings) {
  // A third face on an edge repeats one of the edge's directions: dropped.
  const PreparedMesh fin = prepare_mesh(mesh_fixture("nonmanifold_edge.obj"));
  EXPECT_EQ(fin.dropped_reused_half_edge, 1);
  EXPECT_EQ(fin.num_edges(), 5);
  EXPECT_TRUE(has_warning(fin, "dropped 1 face (0-based id 2) that would be third faces on an edge (first: face 2 "
                              "would be a third face on the edge between vertices 0 and 1)"));
  EXPECT_TRUE(has_warning(fin, "1 vertex is in no kept face"));  // the fin's apex

  const PreparedMesh flipped = prepare_mesh(mesh_fixture("flipped_face.obj"));
  EXPECT_EQ(flipped.dropped_reused_half_edge, 1);
  EXPECT_EQ(flipped.mesh.num_faces(), 3);
  EXPECT_TRUE(has_warning(flipped, "repeats the directed edge 0->1 of an earlier face"));

  const PreparedMesh flat = prepare_mesh(mesh_fixture("degenerate_face.obj"));
  EXPECT_EQ(flat.dropped_zero_area, 2);
  EXPECT_EQ(flat.num_edges(), 6);
  EXPECT_TRUE(has_warning(flat, "dropped 2 faces (0-based ids 4, 5) with zero area"));

  const PreparedMesh iso = prepare_mesh(mesh_fixture("isolated_vertex.obj"));
  EXPECT_EQ(iso.isolated_vertices, 1);
  EXPECT_EQ(iso.num_edges(), 6);
  EXPECT_EQ(iso.warnings.size(), 1u);
  EXPECT_EQ(prepare_mesh(mesh_fixture("tetrahedron.obj")).warnings.size(), 0u);

  io::MeshReadOptions fan;
  fan.polygons = io::PolygonPolicy::FanTriangulate;
  const PreparedMesh quads = prepare_mesh(io::read_mesh(mesh_fixture("quad.obj"), fan));
  EXPECT_TRUE(has_warning(quads, "split into triangles"));
  EXPECT_EQ(quads.num_edges(), 9);
}

TEST(BadMesh, StrictModeRefusesWhatTheReferenceWouldDrop) {
  PrepareOptions strict;
  strict.strict_manifold = true;
  expect_error<Error>([&] { prepare_mesh(mesh_fixture("nonmanifold_edge.obj"), strict); },
                      {"nonmanifold_edge.obj", "face 2 would be a third face on the edge between vertices 0 and 1",
                       "strict_manifold"});
  expect_error<Error>([&] { prepare_mesh(mesh_fixture("flipped_face.obj"), strict); },
                      {"flipped_face.obj", "face 1 repeats the directed edge 0->1"});
  expect_error<Error>([&] { prepare_mesh(mesh_fixture("degenerate_face.obj"), strict); },
                      {"degenerate_face.obj", "face 4 has zero area"});
  EXPECT_EQ(prepare_mesh(mesh_fixture("tetrahedron.obj"), strict).num_edges(), 6);
}

TEST(BadMesh, NothingLeftIsAnError) {
  io::TriangleSoup s;
  s.source = "flat.obj";
  s.vertices = {0, 0, 0, 1, 0, 0, 2, 0, 0};
  s.faces = {0, 1, 2, 0, 0, 1};
  expect_error<Error>([&] { prepare_mesh(s); }, {"flat.obj", "no faces left"});
}

TEST(BadMesh, AugmentingOddFixturesDoesNotCrash) {
  PrepareOptions opts;
  opts.augment.scale_verts = true;
  opts.augment.flip_edges = 0.5;
  opts.augment.slide_verts = 0.5;
  for (const char* file : {"tetrahedron.obj", "strip.obj", "nonmanifold_edge.obj", "flipped_face.obj",
                           "degenerate_face.obj", "isolated_vertex.obj"}) {
    for (FeatureMode mode : {FeatureMode::Parity, FeatureMode::Exact}) {
      opts.mode = mode;
      for (uint64_t seed = 0; seed < 5; ++seed) {
        Rng rng(seed);
        const PreparedMesh p = prepare_mesh(mesh_fixture(file), opts, &rng);
        EXPECT_EQ(static_cast<int64_t>(p.features.size()), 5 * p.num_edges()) << file;
      }
    }
  }
}

std::vector<std::string> meshcnn_files() {
  std::vector<std::string> out;
  for (const char* set : {"shrec_16", "cubes", "ModelNet9", "human_seg", "coseg_aliens", "coseg_chairs",
                          "coseg_vases"}) {
    const std::string root = shared_dataset(set);
    if (root.empty()) continue;
    for (const auto& e : std::filesystem::recursive_directory_iterator(root)) {
      if (e.is_regular_file() && e.path().extension() == ".obj") out.push_back(e.path().string());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

void expect_gemm_invariant(const EdgeMesh& m, std::string& problem) {
  for (int64_t e = 0; e < m.num_edges() && problem.empty(); ++e) {
    for (int k = 0; k < 4; ++k) {
      const int32_t nb = m.gemm[4 * e + k];
      if (nb >= 0 && m.gemm[4 * nb + m.sides[4 * e + k]] != e) {
        problem = m.source + ": gemm[gemm[" + std::to_string(e) + "][" + std::to_string(k) + "]][side] != e";
      }
    }
  }
}

// Every MeshCNN-family mesh: prepared in both modes and with augmentation, the
// gemm/sides invariant holds, nothing is dropped (SOURCES.md: all are clean
// manifolds for MeshCNN), and the clean preparation is fast.
TEST(BadMesh, EverySharedDatasetMeshPrepares) {
  const std::vector<std::string> files = meshcnn_files();
  if (files.empty()) GTEST_SKIP() << "shared data not found under " << GEOGRAD_SHARED_DATA;
  const int64_t n = static_cast<int64_t>(files.size());
  std::vector<std::string> problems(files.size());
  std::vector<int64_t> edges(files.size());
  std::vector<double> seconds(files.size());
  parallel_for(n, 1, [&](int64_t b, int64_t e) {
    for (int64_t i = b; i < e; ++i) {
      try {
        const auto t0 = std::chrono::steady_clock::now();
        const PreparedMesh p = prepare_mesh(files[i]);
        seconds[i] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        edges[i] = p.num_edges();
        if (!p.warnings.empty()) problems[i] = p.warnings.front();
        expect_gemm_invariant(p.mesh, problems[i]);
        PrepareOptions aug;
        aug.mode = FeatureMode::Exact;
        aug.augment = {true, 0.2, 0.2};
        Rng rng(static_cast<uint64_t>(i));
        const PreparedMesh q = prepare_mesh(files[i], aug, &rng);
        if (q.num_edges() != p.num_edges()) problems[i] = files[i] + ": flips changed the edge count";
        expect_gemm_invariant(q.mesh, problems[i]);
      } catch (const std::exception& ex) {
        problems[i] = ex.what();
      }
    }
  });
  double total_seconds = 0;
  int64_t total_edges = 0, shrec = 0;
  double shrec_seconds = 0;
  for (int64_t i = 0; i < n; ++i) {
    EXPECT_TRUE(problems[i].empty()) << problems[i];
    total_seconds += seconds[i];
    total_edges += edges[i];
    if (files[i].find("/shrec_16/") != std::string::npos) {
      ++shrec;
      shrec_seconds += seconds[i];
    }
  }
  std::printf("[ prepared ] %lld meshes, %lld edges, %.3f ms per mesh (read + table + features); "
              "shrec_16 (750 edges) %.3f ms per mesh\n",
              static_cast<long long>(n), static_cast<long long>(total_edges), 1e3 * total_seconds / n,
              shrec ? 1e3 * shrec_seconds / shrec : 0.0);
  // The reference takes ~16 ms per 750-edge mesh; the goal is 10x faster. Assert
  // only the reference's own speed, as the machine is shared.
  if (shrec) {
    EXPECT_LT(shrec_seconds / shrec, 16e-3);
  }
}

}  // namespace
}  // namespace geograd::mesh
