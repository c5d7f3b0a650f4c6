// Generation of the marching-cubes case table (see marching_cubes_table.h and
// recon/marching_cubes.h for the rules).
#include "marching_cubes_table.h"

#include <vector>

#include "geograd/core/error.h"

namespace geograd::recon::mc {
namespace {

using Vec = std::array<double, 3>;

Vec corner_position(int c) { return {double(c & 1), double(c >> 1 & 1), double(c >> 2 & 1)}; }

Vec sub(const Vec& a, const Vec& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec cross(const Vec& a, const Vec& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(const Vec& a, const Vec& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

int edge_between(int a, int b) {
  for (int e = 0; e < 12; ++e) {
    const CubeEdge& E = cube_edges()[e];
    if ((E.from == a && E.to == b) || (E.from == b && E.to == a)) return e;
  }
  GEOGRAD_CHECK(false, "marching cubes: corners ", a, " and ", b, " share no edge");
  return -1;
}

Vec edge_midpoint(int e) {
  const Vec a = corner_position(cube_edges()[e].from), b = corner_position(cube_edges()[e].to);
  return {(a[0] + b[0]) / 2, (a[1] + b[1]) / 2, (a[2] + b[2]) / 2};
}

// The two faces edge e lies on, as a bit mask.
int faces_of_edge(int e) {
  const CubeEdge& E = cube_edges()[e];
  int mask = 0;
  for (int f = 0; f < 6; ++f) {
    const CubeFace& F = cube_faces()[f];
    if (F.axis != E.axis && (E.from >> F.axis & 1) == F.side) mask |= 1 << f;
  }
  return mask;
}

// A directed segment on face f from crossed edge `from` to `to`, cutting off the
// face's corners in `cut` (all inside or all outside).
struct Segment {
  int from, to;
};

Segment oriented_segment(const CubeFace& F, int e0, int e1, const std::vector<int>& cut, bool cut_inside) {
  // In the face plane, the level set's normal points from the inside corners to
  // the outside ones; with the face's outward normal n, walking along N x n keeps
  // the surface (inside the cube) on the left of its outward normal.
  Vec centre{0, 0, 0};
  for (int c : F.corners)
    for (int k = 0; k < 3; ++k) centre[k] += corner_position(c)[k] / 4;
  Vec cut_centre{0, 0, 0};
  for (int c : cut)
    for (int k = 0; k < 3; ++k) cut_centre[k] += corner_position(c)[k] / double(cut.size());
  const Vec towards_outside = cut_inside ? sub(centre, cut_centre) : sub(cut_centre, centre);
  Vec n{0, 0, 0};
  n[F.axis] = F.side ? 1 : -1;
  const Vec walk = cross(towards_outside, n);
  return dot(sub(edge_midpoint(e1), edge_midpoint(e0)), walk) > 0 ? Segment{e0, e1} : Segment{e1, e0};
}

CubeCase make_case(int signs, int face_bits) {
  std::array<int, 12> next;
  next.fill(-1);
  auto add = [&](const Segment& s) {
    GEOGRAD_CHECK(next[s.from] < 0, "marching cubes: edge ", s.from, " leaves twice (signs ", signs, ")");
    next[s.from] = s.to;
  };
  for (int f = 0; f < 6; ++f) {
    const CubeFace& F = cube_faces()[f];
    std::array<bool, 4> in;
    for (int i = 0; i < 4; ++i) in[i] = signs >> F.corners[i] & 1;
    std::array<int, 4> edge;  // face edge i joins corners i and i + 1
    std::vector<int> crossed;
    for (int i = 0; i < 4; ++i) {
      edge[i] = edge_between(F.corners[i], F.corners[(i + 1) % 4]);
      if (in[i] != in[(i + 1) % 4]) crossed.push_back(i);
    }
    if (crossed.size() == 2) {
      // The corners between the two crossings (going round from the first) form one side.
      std::vector<int> side;
      for (int i = crossed[0] + 1; i <= crossed[1]; ++i) side.push_back(F.corners[i]);
      add(oriented_segment(F, edge[crossed[0]], edge[crossed[1]], side, in[crossed[0] + 1]));
    } else if (crossed.size() == 4) {
      // Ambiguous: joined inside corners leave the outside corners cut off alone, and vice versa.
      const bool cut_inside = !(face_bits >> f & 1);
      for (int i = 0; i < 4; ++i)
        if (in[i] == cut_inside)
          add(oriented_segment(F, edge[(i + 3) % 4], edge[i], {F.corners[i]}, cut_inside));
    }
  }
  CubeCase out;
  std::array<bool, 12> seen{};
  int n = 0;
  for (int start = 0; start < 12; ++start) {
    if (next[start] < 0 || seen[start]) continue;
    Loop loop;
    loop.begin = static_cast<uint8_t>(n);
    for (int e = start; !seen[e]; e = next[e]) {
      GEOGRAD_CHECK(next[e] >= 0, "marching cubes: loop broken at edge ", e, " (signs ", signs, ")");
      seen[e] = true;
      out.edges[n++] = static_cast<uint8_t>(e);
    }
    loop.size = static_cast<uint8_t>(n - loop.begin);
    GEOGRAD_CHECK(loop.size >= 3, "marching cubes: a loop of ", int(loop.size), " edges (signs ", signs, ")");
    if (loop.size == 4)
      for (int d = 0; d < 2; ++d)
        loop.split[d] = (faces_of_edge(out.edges[loop.begin + d]) & faces_of_edge(out.edges[loop.begin + d + 2])) == 0;
    out.loops[out.num_loops++] = loop;
  }
  return out;
}

}  // namespace

const std::array<CubeEdge, 12>& cube_edges() {
  static const std::array<CubeEdge, 12> edges = [] {
    std::array<CubeEdge, 12> e{};
    int n = 0;
    for (int c = 0; c < 8; ++c)
      for (int axis = 0; axis < 3; ++axis)
        if (!(c >> axis & 1)) e[n++] = {int8_t(c), int8_t(c | 1 << axis), int8_t(axis)};
    return e;
  }();
  return edges;
}

const std::array<CubeFace, 6>& cube_faces() {
  static const std::array<CubeFace, 6> faces = [] {
    std::array<CubeFace, 6> f{};
    for (int axis = 0; axis < 3; ++axis)
      for (int side = 0; side < 2; ++side) {
        const int u = (axis + 1) % 3, v = (axis + 2) % 3, base = side << axis;
        f[2 * axis + side] = {{int8_t(base), int8_t(base | 1 << u), int8_t(base | 1 << u | 1 << v),
                               int8_t(base | 1 << v)},
                              int8_t(axis), int8_t(side)};
      }
    return f;
  }();
  return faces;
}

uint8_t ambiguous_faces(int signs) {
  uint8_t mask = 0;
  for (int f = 0; f < 6; ++f) {
    const auto& c = cube_faces()[f].corners;
    const bool a = signs >> c[0] & 1, b = signs >> c[1] & 1, cc = signs >> c[2] & 1, d = signs >> c[3] & 1;
    if (a == cc && b == d && a != b) mask |= 1 << f;
  }
  return mask;
}

const CubeCase& cube_case(int signs, int face_bits) {
  static const std::vector<CubeCase> table = [] {
    std::vector<CubeCase> t(256 * 64);
    for (int s = 0; s < 256; ++s) {
      const int ambiguous = ambiguous_faces(s);
      for (int bits = 0; bits < 64; ++bits)
        if ((bits & ~ambiguous) == 0) t[s * 64 + bits] = make_case(s, bits);
    }
    return t;
  }();
  return table[signs * 64 + face_bits];
}

}  // namespace geograd::recon::mc
