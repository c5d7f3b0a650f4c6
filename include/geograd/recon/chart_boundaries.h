#pragma once
// The shared boundaries of a chart atlas, sampled once for all charts, so that
// charts remeshed apart still meet vertex to vertex.
//
// The curves: the mesh edges between two regions (a chart, the faces no chart took,
// or nothing: the mesh's own boundary), split at corners (vertices where a curve
// ends, branches, or separates another pair of regions). Each curve is resampled at
// the target edge length along its 3-D polyline (its corners kept as they are);
// a curve beside faces no chart took keeps its own vertices, so those faces can be
// kept verbatim. A chart's boundary is then the samples of its curves in the order
// of its boundary loop, each with its UV interpolated along the chart's UV edge.
#include <cstdint>
#include <vector>

#include "geograd/io/mesh_io.h"
#include "geograd/recon/charts.h"

namespace geograd::recon {

struct ChartBoundaries {
  std::vector<double> samples;  // S x 3: every boundary sample, corners first
  // Input vertex -> its sample id, for the vertices kept as samples (corners and the
  // vertices of curves beside unchartered faces); -1 for the others.
  std::vector<int32_t> vertex_sample;
  // Per chart: its boundary's sample ids and their UVs (b x 2), in loop order (the
  // chart on the left).
  std::vector<std::vector<int32_t>> chart_samples;
  std::vector<std::vector<double>> chart_uv;
};

// target_edge > 0. A closed curve gets at least three samples. edge_scale, when
// given (one factor > 0 per input vertex, recon/size_field.h), makes the spacing
// target_edge times the scale along the curve: lengths are measured in units of the
// local edge length, each curve edge divided by the mean scale of its ends.
ChartBoundaries sample_chart_boundaries(const io::TriangleSoup& mesh, const Charts& charts, double target_edge,
                                        const std::vector<double>& edge_scale = {});

}  // namespace geograd::recon
