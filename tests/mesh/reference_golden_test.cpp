// Our preparation of a real mesh against the reference implementation's own
// output (tests/data/mesh/reference_T133.txt, written by make_reference_golden.py
// from ranahanocka/MeshCNN): identical edge ids, gemm, sides and edge points;
// features to the golden's 12 printed digits; edge areas to float32 (the
// reference stores them as float32). And flip_edges against the reference's
// flips with the same visiting order (reference_T133_flip.txt).
#include <fstream>
#include <sstream>

#include "geograd/io/mesh_io.h"
#include "geograd/mesh/augment.h"
#include "geograd/mesh/edge_table.h"
#include "geograd/mesh/meshcnn_prepare.h"
#include "mesh/mesh_fixtures.h"

namespace geograd::mesh {
namespace {

TEST(ReferenceGolden, ShrecT133MatchesTheReferenceExactly) {
  const std::string shrec = geograd::testing::shared_dataset("shrec_16");
  if (shrec.empty()) GTEST_SKIP() << "shared data not found under " << GEOGRAD_SHARED_DATA;
  std::ifstream golden(geograd::testing::mesh_fixture("reference_T133.txt"));
  ASSERT_TRUE(golden) << "missing golden file";
  std::string line;
  int64_t edges = -1;
  while (edges < 0 && std::getline(golden, line)) {
    if (line.rfind("edges ", 0) == 0) edges = std::stoll(line.substr(6));
  }
  const PreparedMesh p = prepare_mesh(shrec + "/alien/train/T133.obj");
  ASSERT_EQ(p.num_edges(), edges);
  for (int64_t e = 0; e < edges; ++e) {
    ASSERT_TRUE(std::getline(golden, line)) << "golden ends at edge " << e;
    std::istringstream row(line);
    int32_t ints[14];
    double floats[6];
    for (int32_t& v : ints) row >> v;
    for (double& v : floats) row >> v;
    ASSERT_TRUE(row) << "bad golden line " << e;
    for (int k = 0; k < 2; ++k) ASSERT_EQ(p.mesh.edges[2 * e + k], ints[k]) << "edge " << e;
    for (int k = 0; k < 4; ++k) {
      ASSERT_EQ(p.mesh.gemm[4 * e + k], ints[2 + k]) << "gemm of edge " << e;
      ASSERT_EQ(p.mesh.sides[4 * e + k], ints[6 + k]) << "sides of edge " << e;
      ASSERT_EQ(p.edge_points[4 * e + k], ints[10 + k]) << "edge points of edge " << e;
    }
    for (int c = 0; c < 5; ++c) EXPECT_NEAR(p.features[5 * e + c], floats[c], 1e-10) << "edge " << e << " channel " << c;
    EXPECT_NEAR(p.mesh.edge_areas[e], floats[5], 1e-6 * floats[5]) << "area of edge " << e;
  }
}

// Reads "<key> <n>" then n integers (across lines).
std::vector<int> read_block(std::istream& in, const std::string& key, int per_item) {
  std::string word;
  while (in >> word && word != key) {
    if (word[0] == '#') in.ignore(1 << 20, '\n');
  }
  int n = 0;
  in >> n;
  std::vector<int> out(static_cast<size_t>(n * per_item));
  for (int& v : out) in >> v;
  EXPECT_TRUE(in) << "golden block '" << key << "' is short";
  return out;
}

TEST(ReferenceGolden, FlipEdgesMatchesTheReferenceForTheSameOrder) {
  const std::string shrec = geograd::testing::shared_dataset("shrec_16");
  if (shrec.empty()) GTEST_SKIP() << "shared data not found under " << GEOGRAD_SHARED_DATA;
  std::ifstream golden(geograd::testing::mesh_fixture("reference_T133_flip.txt"));
  ASSERT_TRUE(golden) << "missing golden file";
  const std::vector<int> order = read_block(golden, "order", 1);
  const std::vector<int> want = read_block(golden, "faces", 3);
  io::TriangleSoup s = io::read_mesh(shrec + "/alien/train/T133.obj");
  std::vector<int32_t> faces = remove_non_manifolds(s.vertices, s.faces).faces;
  const int64_t flipped = flip_edges(s.vertices, faces, 0.2, order);
  EXPECT_EQ(flipped, 150);  // floor(0.2 * 750): SHREC has enough flat edges to reach the cap
  ASSERT_EQ(faces.size(), want.size());
  for (size_t i = 0; i < faces.size(); ++i) ASSERT_EQ(faces[i], want[i]) << "face " << i / 3;
  geograd::testing::expect_error<Error>([&] { flip_edges(s.vertices, faces, 0.2, std::vector<int>{0, 1}); },
                                        {"the order lists 2 edges, the mesh has 750"});
}

}  // namespace
}  // namespace geograd::mesh
