#include "dsr_remesh.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <map>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <string>

#include "geograd/core/error.h"
#include "geograd/core/parallel.h"
#include "geograd/recon/chart_boundaries.h"
#include "geograd/recon/chart_remesh.h"
#include "geograd/recon/charts.h"
#include "geograd/recon/constrained_triangulation.h"
#include "geograd/recon/curvature.h"
#include "geograd/recon/mesh_relax.h"
#include "geograd/recon/size_field.h"
#include "unused_vertices.h"

namespace geograd::recon {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// Two charts beside a nearly straight curve may both fill the ear of three
// consecutive samples on it (the curve's chord bends towards one chart in its UV
// and towards the other in the other's): the same triangle twice, with opposite
// orientations, folded onto each other. Dropping both leaves the chord between the
// outer two samples shared by the two charts and the middle sample unused. Returns
// how many such pairs were dropped.
int64_t drop_folded_pairs(std::vector<int32_t>& faces) {
  std::map<std::array<int32_t, 3>, std::vector<size_t>> by_corners;
  for (size_t f = 0; f < faces.size() / 3; ++f) {
    std::array<int32_t, 3> key{faces[3 * f], faces[3 * f + 1], faces[3 * f + 2]};
    std::sort(key.begin(), key.end());
    by_corners[key].push_back(f);
  }
  std::vector<char> drop(faces.size() / 3, 0);
  int64_t dropped = 0;
  // Opposite orientations: one face's corners are the other's reversed, so its
  // first corner is followed by different vertices in the two.
  auto follows = [&](size_t f, int32_t v) {
    for (int k = 0; k < 3; ++k)
      if (faces[3 * f + k] == v) return faces[3 * f + (k + 1) % 3];
    return -1;
  };
  for (const auto& [key, list] : by_corners)
    if (list.size() == 2 && follows(list[0], key[0]) != follows(list[1], key[0]))
      drop[list[0]] = drop[list[1]] = 1, ++dropped;
  std::vector<int32_t> kept;
  for (size_t f = 0; f < drop.size(); ++f)
    if (!drop[f]) kept.insert(kept.end(), faces.begin() + 3 * f, faces.begin() + 3 * f + 3);
  faces = std::move(kept);
  return dropped;
}

// The per-vertex fields the options ask for: edge scales (adaptive) and principal
// directions with their anisotropy |k1 - k2| / (|k1| + |k2|) (aligned); empty when
// not asked for.
struct VertexFields {
  std::vector<double> edge_scale, direction, anisotropy;
};

VertexFields vertex_fields(const io::TriangleSoup& mesh, const RemeshOptions& options,
                           std::vector<std::string>& warnings) {
  VertexFields out;
  if (!options.adaptive && !options.align_curvature) return out;
  const PrincipalCurvatures c = principal_curvatures(mesh);
  if (!c.unfitted.empty())
    warnings.push_back(std::to_string(c.unfitted.size()) + " of " + std::to_string(mesh.num_vertices()) +
                       " vertices have too few neighbours for a curvature fit: they count as flat and without a "
                       "direction");
  if (options.adaptive) out.edge_scale = curvature_edge_scale(mesh, c);
  if (options.align_curvature) {
    out.direction = c.d1;
    for (size_t v = 0; v < c.k1.size(); ++v) {
      const double total = std::abs(c.k1[v]) + std::abs(c.k2[v]);
      out.anisotropy.push_back(total > 0 ? std::abs(c.k1[v] - c.k2[v]) / total : 0.0);  // unfitted: all 0
    }
  }
  return out;
}

// A chart's share of a per-vertex field with `width` values per vertex.
std::vector<double> chart_field(const std::vector<double>& field, const Chart& chart, int width) {
  std::vector<double> out;
  if (field.empty()) return out;
  for (int32_t v : chart.vertices) out.insert(out.end(), field.begin() + width * v, field.begin() + width * v + width);
  return out;
}

}  // namespace

RemeshResult dsr_remesh(const io::TriangleSoup& mesh, const RemeshOptions& options, double target_edge) {
  RemeshResult out;
  out.target_edge = target_edge;
  out.passes = 1;
  auto t = Clock::now();
  const Charts charts = make_charts(mesh);
  out.stages.push_back({"charts", seconds_since(t)});
  GEOGRAD_CHECK(!charts.charts.empty(), mesh.source, ": remesh: no chart could be made (",
                charts.failed.empty() ? std::string("no faces") : charts.failed.front().reason, ")");
  for (const FailedChart& f : charts.failed) {
    out.failed_charts.push_back({-1, static_cast<int64_t>(f.faces.size()), f.reason, "kept as they are"});
    out.warnings.push_back(std::to_string(f.faces.size()) + " faces kept as they are: " + f.reason);
  }

  t = Clock::now();
  const VertexFields fields = vertex_fields(mesh, options, out.warnings);
  if (options.adaptive || options.align_curvature) out.stages.push_back({"curvature", seconds_since(t)});

  t = Clock::now();
  const ChartBoundaries boundaries = sample_chart_boundaries(mesh, charts, target_edge, fields.edge_scale);
  out.stages.push_back({"boundaries", seconds_since(t)});

  t = Clock::now();
  const int64_t n = static_cast<int64_t>(charts.charts.size());
  std::vector<ChartRemeshResult> pieces(static_cast<size_t>(n));
  std::vector<std::string> failures(static_cast<size_t>(n));
  std::mutex progress_mutex;
  int64_t done = 0;
  const auto optimisation_start = Clock::now();
  parallel_for_each(n, [&](int64_t c) {
    const Chart& chart = charts.charts[c];
    ChartDomain d;
    d.uv = chart.uv;
    d.faces = chart.triangles;
    for (int32_t v : chart.vertices) d.xyz.insert(d.xyz.end(), mesh.vertices.begin() + 3 * v, mesh.vertices.begin() + 3 * v + 3);
    d.boundary_uv = boundaries.chart_uv[c];
    for (int32_t s : boundaries.chart_samples[c])
      d.boundary_xyz.insert(d.boundary_xyz.end(), boundaries.samples.begin() + 3 * s, boundaries.samples.begin() + 3 * s + 3);
    d.edge_scale = chart_field(fields.edge_scale, chart, 1);
    d.direction = chart_field(fields.direction, chart, 3);
    d.anisotropy = chart_field(fields.anisotropy, chart, 1);
    ChartRemeshOptions o;
    o.target_edge = target_edge;
    o.steps = options.steps;
    o.seed = options.seed + static_cast<uint64_t>(c);
    try {
      pieces[c] = remesh_chart(d, o);
    } catch (const Error& e) {
      failures[c] = e.what();
      pieces[c].uv = d.boundary_uv;
      pieces[c].xyz = d.boundary_xyz;
      pieces[c].faces = constrained_delaunay(d.boundary_uv, static_cast<int64_t>(d.boundary_uv.size() / 2));
    }
    if (!options.progress) return;
    std::lock_guard<std::mutex> lock(progress_mutex);
    ++done;
    const double elapsed = seconds_since(optimisation_start);
    char line[160];
    std::snprintf(line, sizeof line, "chart %lld/%lld: %zu vertices, %zu faces%s; %.1f s, ETA %.0f s",
                  static_cast<long long>(done), static_cast<long long>(n), pieces[c].xyz.size() / 3,
                  pieces[c].faces.size() / 3, failures[c].empty() ? "" : " (filled from its boundary)", elapsed,
                  elapsed / static_cast<double>(done) * static_cast<double>(n - done));
    options.progress(line);
  });
  out.stages.push_back({"optimisation", seconds_since(t)});
  int64_t exact = 0, constrained = 0;
  for (int64_t c = 0; c < n; ++c) {
    if (failures[c].empty()) continue;
    out.failed_charts.push_back({c, static_cast<int64_t>(charts.charts[c].faces.size()), failures[c],
                                 "filled from its boundary samples"});
    out.warnings.push_back("chart " + std::to_string(c) + " filled without interior vertices: " + failures[c]);
    exact += pieces[c].exact_fallback && !pieces[c].constrained_fallback;
    constrained += pieces[c].constrained_fallback;
  }
  if (exact + constrained > 0)
    out.warnings.push_back("of " + std::to_string(n) + " charts, " + std::to_string(exact) +
                           " took the exact regular triangulation and " + std::to_string(constrained) +
                           " the constrained Delaunay one (their soft triangles did not tile them)");

  t = Clock::now();
  out.vertices = boundaries.samples;
  auto add_vertex = [&](const double* x) {
    out.vertices.insert(out.vertices.end(), x, x + 3);
    return static_cast<int32_t>(out.vertices.size() / 3 - 1);
  };
  for (int64_t c = 0; c < n; ++c) {
    const std::vector<int32_t>& samples = boundaries.chart_samples[c];
    const ChartRemeshResult& r = pieces[c];
    std::vector<int32_t> id(r.xyz.size() / 3);
    for (size_t i = 0; i < id.size(); ++i) id[i] = i < samples.size() ? samples[i] : add_vertex(&r.xyz[3 * i]);
    for (int32_t v : r.faces) out.faces.push_back(id[v]);
  }
  std::vector<int32_t> kept(static_cast<size_t>(mesh.num_vertices()), -1);
  for (int64_t f = 0; f < mesh.num_faces(); ++f) {
    if (charts.face_chart[f] >= 0) continue;
    for (int k = 0; k < 3; ++k) {
      const int32_t v = mesh.faces[3 * f + k];
      if (kept[v] < 0) kept[v] = boundaries.vertex_sample[v] >= 0 ? boundaries.vertex_sample[v] : add_vertex(&mesh.vertices[3 * v]);
      out.faces.push_back(kept[v]);
    }
  }
  const int64_t folds = drop_folded_pairs(out.faces);
  if (folds > 0)
    out.warnings.push_back(std::to_string(folds) + " pair(s) of charts filled the same boundary ear folded onto each "
                           "other; both triangles dropped");
  out.stages.push_back({"stitching", seconds_since(t)});

  // The clean-up pass (recon/mesh_relax.h): the charts' seams, corners and narrow
  // strips are where dsr's own triangles are worst, and only a pass over the
  // stitched mesh can move the shared boundary samples.
  t = Clock::now();
  MeshRelaxOptions relax;
  relax.target_edge = target_edge;
  relax.feature_deg = options.sharp_angle_deg;
  relax.min_vertices = options.target_vertices;  // collapses towards the budget, not below it
  relax.keep_directions = options.align_curvature;
  relax_mesh(out.vertices, out.faces, mesh, relax);
  drop_unused_vertices(out.vertices, out.faces);
  out.stages.push_back({"relax", seconds_since(t)});
  return out;
}

}  // namespace geograd::recon
