#pragma once
// Point location in a chart's UV mesh: which triangle holds a 2-D point, and
// where in it (barycentric coordinates).
//
// A uniform grid over the UV bounding box (about one triangle per cell, each
// triangle listed in the cells its bounding box covers) rather than CGAL's AABB
// tree on triangles embedded at z = 0: a chart's triangles are of similar size
// (LSCM keeps shapes), so a grid answers a query from one cell with no tree
// descent, builds in one pass, and keeps recon's lifting free of CGAL (and of its
// -frounding-math, which the tensor code must not see).
#include <cstdint>
#include <vector>

namespace geograd::recon {

struct UvLocation {
  std::vector<int32_t> face;  // n: the triangle
  std::vector<double> bary;   // n x 3: weights of its three corners, >= 0, summing to 1
  std::vector<char> inside;   // n: 1 when the point lies in the triangle (boundary included)
};

class UvLocator {
 public:
  // uv: V x 2, triangles: F x 3 (at least one). Errors: sizes, indices out of
  // range, a non-finite coordinate.
  UvLocator(std::vector<double> uv, std::vector<int32_t> triangles);

  // points: n x 2. A point inside the mesh gets the lowest-numbered triangle
  // holding it; a point outside gets the nearest triangle and the barycentric
  // coordinates of the nearest point of it (clamped).
  UvLocation locate(const std::vector<double>& points) const;

 private:
  struct Hit {
    int32_t face = -1;
    double dist2 = 0, bary[3] = {0, 0, 0};
  };
  Hit closest(int32_t face, double x, double y) const;
  int64_t cell(int64_t cx, int64_t cy) const { return cy * nx_ + cx; }

  std::vector<double> uv_;
  std::vector<int32_t> triangles_;
  double x0_ = 0, y0_ = 0, cell_ = 1;
  int64_t nx_ = 1, ny_ = 1;
  std::vector<int64_t> offsets_;  // cells + 1
  std::vector<int32_t> members_;  // triangles per cell, ascending
};

}  // namespace geograd::recon
