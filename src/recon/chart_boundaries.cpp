#include "geograd/recon/chart_boundaries.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <unordered_map>

#include "geograd/core/error.h"
#include "geograd/recon/polygon.h"

namespace geograd::recon {
namespace {

constexpr int32_t kUnchartered = -1;  // face_chart of the faces no chart took
constexpr int32_t kOutside = -2;      // beyond the mesh's own boundary

struct Sample {
  int32_t id;
  int32_t edge;  // on the curve's edge (vertices[edge], vertices[edge + 1])
  double t;
};

struct Curve {
  int32_t first_edge = 0;         // its first boundary edge (all of them separate the same regions)
  std::vector<int32_t> vertices;  // from corner to corner (the same one for a closed curve)
  std::vector<Sample> inner;      // the samples strictly between its ends, in order
};

struct DirectedEdge {
  int32_t curve, edge;
  bool forward;
};

uint64_t key(int32_t a, int32_t b) { return (static_cast<uint64_t>(static_cast<uint32_t>(a)) << 32) | static_cast<uint32_t>(b); }

double distance(const std::vector<double>& v, int32_t a, int32_t b) {
  return std::sqrt((v[3 * a] - v[3 * b]) * (v[3 * a] - v[3 * b]) + (v[3 * a + 1] - v[3 * b + 1]) * (v[3 * a + 1] - v[3 * b + 1]) +
                   (v[3 * a + 2] - v[3 * b + 2]) * (v[3 * a + 2] - v[3 * b + 2]));
}

}  // namespace

ChartBoundaries sample_chart_boundaries(const io::TriangleSoup& mesh, const Charts& charts, double target_edge,
                                        const std::vector<double>& edge_scale) {
  GEOGRAD_CHECK(target_edge > 0 && std::isfinite(target_edge), "sample_chart_boundaries: target edge ", target_edge,
                " must be positive");
  const int64_t V = mesh.num_vertices(), F = mesh.num_faces();
  GEOGRAD_CHECK(static_cast<int64_t>(charts.face_chart.size()) == F, "sample_chart_boundaries: ",
                charts.face_chart.size(), " face labels for ", F, " faces");
  GEOGRAD_CHECK(edge_scale.empty() || static_cast<int64_t>(edge_scale.size()) == V, "sample_chart_boundaries: ",
                edge_scale.size(), " edge scales for ", V, " vertices");
  for (double s : edge_scale)
    GEOGRAD_CHECK(s > 0 && std::isfinite(s), "sample_chart_boundaries: edge scale ", s, " is not positive");

  // The regions on the sides of every edge; an edge between two (or more) is a boundary edge.
  std::unordered_map<uint64_t, std::vector<int32_t>> sides;
  for (int64_t f = 0; f < F; ++f)
    for (int k = 0; k < 3; ++k) {
      const int32_t a = mesh.faces[3 * f + k], b = mesh.faces[3 * f + (k + 1) % 3];
      sides[key(std::min(a, b), std::max(a, b))].push_back(charts.face_chart[f]);
    }
  std::vector<std::set<int32_t>> edge_regions;
  std::vector<std::pair<int32_t, int32_t>> edges;
  std::vector<std::vector<int32_t>> at(static_cast<size_t>(V));  // boundary edges at each vertex
  for (const auto& [k, regions] : sides) {
    std::set<int32_t> r(regions.begin(), regions.end());
    if (regions.size() == 1) r.insert(kOutside);
    if (r.size() < 2) continue;
    const auto a = static_cast<int32_t>(k >> 32), b = static_cast<int32_t>(k & 0xffffffffu);
    at[a].push_back(static_cast<int32_t>(edges.size()));
    at[b].push_back(static_cast<int32_t>(edges.size()));
    edges.emplace_back(a, b);
    edge_regions.push_back(std::move(r));
  }
  for (auto& list : at) std::sort(list.begin(), list.end(), [&](int32_t x, int32_t y) { return edges[x] < edges[y]; });
  std::vector<char> corner(static_cast<size_t>(V), 0);
  for (int64_t v = 0; v < V; ++v)
    corner[v] = !at[v].empty() && (at[v].size() != 2 || edge_regions[at[v][0]] != edge_regions[at[v][1]]);

  // Trace the curves from the corners, then the closed ones (from their smallest vertex).
  std::vector<Curve> curves;
  std::vector<char> used(edges.size(), 0);
  auto trace = [&](int32_t start, int32_t first_edge) {
    Curve c;
    c.first_edge = first_edge;
    c.vertices.push_back(start);
    int32_t v = start, e = first_edge;
    while (true) {
      used[e] = 1;
      v = edges[e].first == v ? edges[e].second : edges[e].first;
      c.vertices.push_back(v);
      if (corner[v]) break;
      const int32_t next = at[v][0] == e ? at[v][1] : at[v][0];
      if (used[next]) break;
      e = next;
    }
    curves.push_back(std::move(c));
  };
  for (int32_t v = 0; v < V; ++v)
    if (corner[v])
      for (int32_t e : at[v])
        if (!used[e]) trace(v, e);
  for (size_t e = 0; e < edges.size(); ++e)
    if (!used[e]) {
      const int32_t start = std::min(edges[e].first, edges[e].second);
      corner[start] = 1;
      trace(start, at[start][0]);
    }

  std::unordered_map<uint64_t, DirectedEdge> directed;
  for (size_t c = 0; c < curves.size(); ++c) {
    const auto& vs = curves[c].vertices;
    for (int32_t e = 0; e + 1 < static_cast<int32_t>(vs.size()); ++e) {
      directed[key(vs[e], vs[e + 1])] = {static_cast<int32_t>(c), e, true};
      directed[key(vs[e + 1], vs[e])] = {static_cast<int32_t>(c), e, false};
    }
  }

  // Each chart's loop as legs (a curve and its direction), from one of its corners.
  struct Leg {
    int32_t curve;
    bool forward;
    size_t at;  // position of its first vertex in the chart's boundary loop
  };
  std::vector<std::vector<Leg>> legs(charts.charts.size());
  for (size_t c = 0; c < charts.charts.size(); ++c) {
    const Chart& chart = charts.charts[c];
    const size_t b = chart.boundary.size();
    auto vertex = [&](size_t i) { return chart.vertices[chart.boundary[i % b]]; };
    size_t start = 0;
    while (start < b && !corner[vertex(start)]) ++start;
    GEOGRAD_CHECK(start < b, "sample_chart_boundaries: the boundary of chart ", c, " has no corner");
    for (size_t walked = 0; walked < b;) {
      const size_t i = start + walked;
      const auto found = directed.find(key(vertex(i), vertex(i + 1)));
      GEOGRAD_CHECK(found != directed.end(), "sample_chart_boundaries: boundary edge ", vertex(i), "-", vertex(i + 1),
                    " of chart ", c, " is on no curve");
      const Curve& curve = curves[found->second.curve];
      const size_t len = curve.vertices.size() - 1;
      GEOGRAD_CHECK(vertex(i + len) == (found->second.forward ? curve.vertices.back() : curve.vertices.front()),
                    "sample_chart_boundaries: the boundary of chart ", c, " leaves curve ", found->second.curve,
                    " half-way");
      legs[c].push_back({found->second.curve, found->second.forward, i % b});
      walked += len;
    }
  }

  // Pieces per curve: its length over the target (a closed curve at least 3; a curve
  // beside unchartered faces its own edges), raised where a chart would get fewer
  // than three samples.
  std::vector<std::vector<double>> length(curves.size());
  std::vector<int64_t> pieces(curves.size());
  std::vector<char> kept(curves.size());
  for (size_t c = 0; c < curves.size(); ++c) {
    const auto& vs = curves[c].vertices;
    length[c].assign(vs.size(), 0.0);
    for (size_t e = 0; e + 1 < vs.size(); ++e) {
      const double local = edge_scale.empty() ? 1.0 : (edge_scale[vs[e]] + edge_scale[vs[e + 1]]) / 2;
      length[c][e + 1] = length[c][e] + distance(mesh.vertices, vs[e], vs[e + 1]) / local;
    }
    kept[c] = edge_regions[curves[c].first_edge].count(kUnchartered) > 0;
    const bool closed = vs.front() == vs.back();
    pieces[c] = kept[c] ? static_cast<int64_t>(vs.size()) - 1
                        : std::max<int64_t>(closed ? 3 : 1, std::llround(length[c].back() / target_edge));
  }
  for (const auto& chart_legs : legs) {
    auto count = [&] {
      int64_t n = 0;
      for (const Leg& l : chart_legs) n += pieces[l.curve];
      return n;
    };
    while (count() < 3) {
      int32_t longest = -1;
      for (const Leg& l : chart_legs)
        if (!kept[l.curve] && (longest < 0 || length[l.curve].back() / pieces[l.curve] >
                                                   length[longest].back() / pieces[longest]))
          longest = l.curve;
      GEOGRAD_CHECK(longest >= 0, "sample_chart_boundaries: a chart's boundary has fewer than 3 vertices");
      ++pieces[longest];
    }
  }

  // Samples and per-chart lists for the current pieces (every curve from scratch).
  auto build = [&] {
    ChartBoundaries out;
    for (Curve& curve : curves) curve.inner.clear();
    out.vertex_sample.assign(static_cast<size_t>(V), -1);
    auto add_sample = [&](int32_t v0, int32_t v1, double t) {
      for (int k = 0; k < 3; ++k) out.samples.push_back((1 - t) * mesh.vertices[3 * v0 + k] + t * mesh.vertices[3 * v1 + k]);
      return static_cast<int32_t>(out.samples.size() / 3 - 1);
    };
    for (int32_t v = 0; v < V; ++v)
      if (corner[v]) out.vertex_sample[v] = add_sample(v, v, 0);
    for (size_t c = 0; c < curves.size(); ++c) {
      Curve& curve = curves[c];
      const auto& vs = curve.vertices;
      const auto& len = length[c];
      int32_t e = 0;
      for (int64_t q = 1; q < pieces[c]; ++q) {
        if (kept[c]) {
          out.vertex_sample[vs[q]] = add_sample(vs[q], vs[q], 0);
          curve.inner.push_back({out.vertex_sample[vs[q]], static_cast<int32_t>(q), 0.0});
          continue;
        }
        const double s = len.back() * q / pieces[c];
        while (e + 2 < static_cast<int32_t>(vs.size()) && len[e + 1] <= s) ++e;
        const double span = len[e + 1] - len[e];
        const double t = span > 0 ? std::clamp((s - len[e]) / span, 0.0, 1.0) : 0.0;
        curve.inner.push_back({add_sample(vs[e], vs[e + 1], t), e, t});
      }
    }

    // Each chart's samples and UVs, leg by leg.
    for (size_t c = 0; c < charts.charts.size(); ++c) {
      const Chart& chart = charts.charts[c];
      auto local = [&](int32_t v) {
        return static_cast<size_t>(std::lower_bound(chart.vertices.begin(), chart.vertices.end(), v) - chart.vertices.begin());
      };
      std::vector<int32_t> ids;
      std::vector<double> uv;
      auto add = [&](int32_t id, int32_t v0, int32_t v1, double t) {
        const size_t a = local(v0), z = local(v1);
        ids.push_back(id);
        uv.push_back((1 - t) * chart.uv[2 * a] + t * chart.uv[2 * z]);
        uv.push_back((1 - t) * chart.uv[2 * a + 1] + t * chart.uv[2 * z + 1]);
      };
      for (const Leg& leg : legs[c]) {
        const Curve& curve = curves[leg.curve];
        const int32_t first = leg.forward ? curve.vertices.front() : curve.vertices.back();
        add(out.vertex_sample[first], first, first, 0);
        for (size_t q = 0; q < curve.inner.size(); ++q) {
          const Sample& s = curve.inner[leg.forward ? q : curve.inner.size() - 1 - q];
          add(s.id, curve.vertices[s.edge], curve.vertices[s.edge + 1], s.t);
        }
      }
      out.chart_samples.push_back(std::move(ids));
      out.chart_uv.push_back(std::move(uv));
    }
    return out;
  };

  // A coarse resampling of a wiggly curve can cut across its chart (a polygon that
  // crosses itself, which no triangulation tiles): such a chart's curves keep their
  // own vertices (its boundary as the charts made it, a simple polygon), and the
  // charts beside them are checked again.
  ChartBoundaries out = build();
  for (int round = 0; round < 8; ++round) {
    bool changed = false;
    for (size_t c = 0; c < charts.charts.size(); ++c) {
      if (!polygon_crosses_itself(out.chart_uv[c])) continue;
      for (const Leg& l : legs[c])
        if (!kept[l.curve]) kept[l.curve] = 1, pieces[l.curve] = static_cast<int64_t>(curves[l.curve].vertices.size()) - 1, changed = true;
    }
    if (!changed) break;
    out = build();
  }
  return out;
}

}  // namespace geograd::recon
