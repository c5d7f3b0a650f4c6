// MeshTopology's helpers: the checker the pooling tests rely on must catch each
// kind of broken table, faces and Euler characteristic must come out right on
// known meshes, and pinched vertices must be counted.
#include <gtest/gtest.h>

#include "geograd/mesh/mesh_topology.h"
#include "mesh/pool_fixtures.h"

using namespace geograd;
using namespace geograd::testing;

namespace {

void expect_broken(const mesh::MeshTopology& t, const std::string& part) {
  const std::string m = mesh::check_topology(t);
  EXPECT_NE(m.find(part), std::string::npos) << "expected '" << part << "', got '" << m << "'";
}

}  // namespace

TEST(PoolTopology, GeneratedMeshesAreConsistentWithTheirEulerCharacteristic) {
  struct Case {
    Soup soup;
    int64_t euler, faces;
  };
  for (const Case& c : {Case{icosphere(2), 2, 320}, Case{torus(10, 6), 0, 120}, Case{grid(5, 4), 1, 40},
                        Case{with_valence3(icosphere(1), 3), 2, 82}}) {
    const mesh::MeshTopology t = topology(c.soup);
    EXPECT_EQ(mesh::check_topology(t), "") << c.soup.name;
    EXPECT_EQ(mesh::pinched_vertices(t), 0) << c.soup.name;
    EXPECT_EQ(mesh::euler_characteristic(t), c.euler) << c.soup.name;
    EXPECT_EQ(static_cast<int64_t>(mesh::topology_faces(t).size()), 3 * c.faces) << c.soup.name;
  }
}

// The faces read back from gemm are the input faces, with their orientation.
TEST(PoolTopology, FacesComeBackWithTheirOrientation) {
  const Soup s = icosphere(1);
  const std::vector<int32_t> f = mesh::topology_faces(topology(s));
  auto canonical = [](const int32_t* t) {  // rotate so the smallest id comes first
    const int k = static_cast<int>(std::min_element(t, t + 3) - t);
    return std::array<int32_t, 3>{t[k], t[(k + 1) % 3], t[(k + 2) % 3]};
  };
  std::vector<std::array<int32_t, 3>> want, got;
  for (size_t i = 0; i < s.faces.size(); i += 3) want.push_back(canonical(&s.faces[i]));
  for (size_t i = 0; i < f.size(); i += 3) got.push_back(canonical(&f[i]));
  std::sort(want.begin(), want.end());
  std::sort(got.begin(), got.end());
  EXPECT_EQ(got, want);
}

TEST(PoolTopology, CheckerCatchesEachKindOfDamage) {
  const mesh::MeshTopology good = topology(icosphere(1));
  ASSERT_EQ(mesh::check_topology(good), "");
  {
    mesh::MeshTopology t = good;
    t.sides[4 * 5 + 1] = (t.sides[4 * 5 + 1] + 1) % 4;
    expect_broken(t, "not mirrored");
  }
  {
    mesh::MeshTopology t = good;  // slots 0 and 1 swapped: still a triangle, wrong orientation
    std::swap(t.gemm[4 * 7], t.gemm[4 * 7 + 1]);
    std::swap(t.sides[4 * 7], t.sides[4 * 7 + 1]);
    for (int k = 0; k < 2; ++k) t.sides[4 * t.gemm[4 * 7 + k] + t.sides[4 * 7 + k]] = k;
    expect_broken(t, "oriented inconsistently");
  }
  {
    mesh::MeshTopology t = good;
    t.gemm[4 * 3 + 2] = -1;
    expect_broken(t, "one of the neighbours");
  }
  {
    mesh::MeshTopology t = good;
    t.edges[1] = t.edges[0];  // edge 0: checked first
    expect_broken(t, "not two distinct live vertices");
  }
  {
    mesh::MeshTopology t = good;
    t.vertex_alive[t.edges[0]] = 0;
    expect_broken(t, "not two distinct live vertices");
  }
  {
    mesh::MeshTopology t = good;
    const int32_t v = t.edges[2 * 4];
    t.ve[v].erase(std::find(t.ve[v].begin(), t.ve[v].end(), 4));
    expect_broken(t, "missing from the edge list");
  }
  {
    mesh::MeshTopology t = good;  // edge 20 renamed onto the vertices of a non-adjacent edge
    t.edges[2 * 20] = t.edges[2 * 60], t.edges[2 * 20 + 1] = t.edges[2 * 60 + 1];
    EXPECT_NE(mesh::check_topology(t), "");
  }
}

// Two tetrahedra-like cones glued at one vertex: a bowtie of two closed fans.
TEST(PoolTopology, PinchedVerticesAreCounted) {
  Soup a = icosphere(0), b = icosphere(0);
  Soup s{"two_spheres_at_a_point", a.vertices, a.faces};
  const int32_t offset = static_cast<int32_t>(a.vertices.size() / 3) - 1;  // b's vertex 0 becomes a's vertex 11
  for (size_t i = 3; i < b.vertices.size(); ++i) s.vertices.push_back(b.vertices[i] + 5);
  for (int32_t v : b.faces) s.faces.push_back(v == 0 ? 11 : v + offset);
  const mesh::MeshTopology t = topology(s);
  EXPECT_EQ(mesh::check_topology(t), "");
  EXPECT_EQ(mesh::pinched_vertices(t), 1);
  EXPECT_EQ(mesh::euler_characteristic(t), 3);  // 23 - 60 + 40
}
