#pragma once
// Charts: a triangle mesh cut into near-developable pieces, each a topological disc
// with a valid least-squares conformal map to the plane (the preprocessing of
// Differentiable Surface Triangulation, Rakotosaona et al. 2021).
//
// Segmentation: variational shape approximation with the L21 metric
// (recon/shape_approximation.h). Its proxies are planes and a region gathers faces
// whose normals are close to its plane's, so a region is near-planar, hence
// near-developable: it flattens with little distortion. (The method's spectral
// clustering groups faces by adjacency only; validity is then enforced after the
// fact, as here.) The number of proxies is max(target_charts,
// ceil(V / max_chart_vertices)); each region is split into its connected pieces.
//
// Every piece then goes through these steps, and when one fails the piece is split
// in two and both halves start again (recursively, at most max_split_depth times):
//   1. at most max_chart_vertices vertices;
//   2. a disc: V - E + F = 1 with exactly one boundary loop and no boundary vertex
//      touched twice by it. A piece with several loops or a handle is split rather
//      than cut along a seam: a split is never worse than a cut (both add boundary)
//      and needs no shortest paths, which fail on exactly the pieces that need them
//      (thin rings, pinched regions);
//   3. LSCM (recon/lscm.h), pinning two boundary vertices far apart (the boundary
//      vertex farthest from the first, and the one farthest from that);
//   4. validity: no UV triangle with signed area <= 0 (flipped or degenerate), no
//      self-intersection of the UV boundary polygon (with every triangle positive,
//      that is exactly "no two UV triangles overlap"), and distortion within the
//      bounds below.
// A split cuts the piece by the plane through the area-weighted median of its face
// centroids, normal to their principal axis, then takes connected pieces again. A
// piece that still fails at the depth bound (or cannot be split: one face) is
// reported in `failed` with the reason of its last failure. Last, neighbouring
// charts are merged while their union passes steps 1-4 (the smallest chart first,
// with the neighbour sharing most edges first; each pair tried once): that undoes
// the proxies' over-segmentation of flat or gently curved areas (a plane is one
// chart) and the slivers VSA leaves along sharp features.
//
// Scale: UVs are scaled so that a chart's total UV area equals its 3-D area (a
// least-squares-free, outlier-free match; the method's 20% edge-length quantile
// depends on the triangulation). Distortion, per triangle, from the singular values
// s1 >= s2 > 0 of the affine map from the 3-D triangle (in its own plane) to its
// scaled UV triangle:
//   angle distortion  s1 / s2 - 1       (0 for a conformal, angle-preserving map)
//   area distortion   |log(s1 * s2)|    (|log| of UV area over 3-D area; 0 for
//                                        equal areas)
// A chart's max is over its triangles, its mean weighted by 3-D area.
//
// Input problems never stop the others: faces that repeat a vertex or have zero area
// (below 1e-12 of the mean face area), and faces the half-edge mesh refuses (a third
// face on an edge, a non-manifold vertex, an orientation opposite to a neighbour's)
// are listed in `failed` with that reason; several components, holes and tiny meshes
// are handled as any other surface.
#include <cstdint>
#include <string>
#include <vector>

#include "geograd/io/mesh_io.h"

namespace geograd::recon {

struct ChartOptions {
  int32_t target_charts = 10;        // VSA proxies (at least)
  int32_t max_chart_vertices = 1000;  // as the method's patches (under 1000 vertices)
  double max_angle_distortion = 0.5;     // per triangle: s1 / s2 <= 1.5
  double max_area_distortion = 0.6931;   // per triangle: area ratio within [1/2, 2] (log 2)
  int32_t max_split_depth = 12;
  int32_t vsa_iterations = 20;
};

struct ChartDistortion {
  double max_angle = 0, mean_angle = 0;  // s1 / s2 - 1
  double max_area = 0, mean_area = 0;    // |log(s1 s2)|
};

struct Chart {
  std::vector<int32_t> faces;      // input face ids, ascending
  std::vector<int32_t> vertices;   // chart vertex -> input vertex id, ascending
  std::vector<int32_t> triangles;  // faces.size() x 3 chart vertex ids, input winding
  std::vector<double> uv;          // vertices.size() x 2, at 3-D scale
  std::vector<int32_t> boundary;   // the boundary loop, chart vertex ids, the chart on its left
  double area = 0;                 // 3-D surface area (= its UV area)
  ChartDistortion distortion;
};

struct FailedChart {
  std::vector<int32_t> faces;  // input face ids, ascending
  std::string reason;
};

struct Charts {
  std::vector<Chart> charts;
  std::vector<FailedChart> failed;
  std::vector<int32_t> face_chart;  // per input face: its chart, or -1 (failed)
};

// Every face of `mesh` lands in exactly one chart or one failed entry.
// Errors (thrown): options out of range.
Charts make_charts(const io::TriangleSoup& mesh, const ChartOptions& options = {});

// The distortion of a UV map of triangles (F x 3 into vertices V x 3 and uv V x 2),
// as defined above, without rescaling; triangles with a UV area <= 0 count as
// infinite distortion.
ChartDistortion chart_distortion(const std::vector<double>& vertices, const std::vector<int32_t>& triangles,
                                 const std::vector<double>& uv);

// Over several charts: the largest maxima, the means weighted by chart area.
ChartDistortion overall_distortion(const std::vector<Chart>& charts);

}  // namespace geograd::recon
