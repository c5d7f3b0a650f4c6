#include "geograd/graph/csr.h"

#include <algorithm>
#include <numeric>
#include <string>

#include "geograd/ops/index.h"
#include "geograd/ops/shape.h"

namespace geograd::graph {

namespace {

Tensor int32_tensor(const std::vector<int32_t>& v) {
  return Tensor::from_vector(v, Shape{static_cast<int64_t>(v.size())});
}

void check_values(const Tensor& values, int64_t edges, const char* what) {
  if (!values.defined()) return;
  GEOGRAD_CHECK_SHAPE((values.dtype() == DType::F32 || values.dtype() == DType::F64) &&
                          (values.dim() == 1 || values.dim() == 2) && values.size(0) == edges,
                      what, ": edge values must be float (E) or (E, H) with E = ", edges, ", got ",
                      values.shape().str(), " ", dtype_name(values.dtype()));
}

// Edges as (target, source) pairs, sorted, with the permutation that sorted them.
struct SortedEdges {
  std::vector<std::pair<int32_t, int32_t>> edges;
  std::vector<int64_t> order;  // edges[k] was input edge order[k]
};

SortedEdges sort_edges(std::vector<std::pair<int32_t, int32_t>> edges) {
  SortedEdges s;
  s.order.resize(edges.size());
  std::iota(s.order.begin(), s.order.end(), int64_t{0});
  std::stable_sort(s.order.begin(), s.order.end(), [&](int64_t a, int64_t b) { return edges[a] < edges[b]; });
  s.edges.reserve(edges.size());
  for (int64_t k : s.order) s.edges.push_back(edges[k]);
  return s;
}

// CSR arrays of sorted, duplicate-free (target, source) pairs.
CsrGraph csr_of_sorted(int64_t num_nodes, const std::vector<std::pair<int32_t, int32_t>>& edges, Tensor values) {
  std::vector<int32_t> offsets(num_nodes + 1, 0), columns;
  columns.reserve(edges.size());
  for (const auto& [t, s] : edges) {
    ++offsets[t + 1];
    columns.push_back(s);
  }
  for (int64_t i = 0; i < num_nodes; ++i) offsets[i + 1] += offsets[i];
  return CsrGraph(num_nodes, std::move(offsets), std::move(columns), std::move(values));
}

CsrGraph unique_edges(int64_t num_nodes, std::vector<std::pair<int32_t, int32_t>> edges) {
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  return csr_of_sorted(num_nodes, edges, Tensor());
}

}  // namespace

CsrGraph::CsrGraph(int64_t num_nodes, std::vector<int32_t> offsets, std::vector<int32_t> columns, Tensor values) {
  GEOGRAD_CHECK_SHAPE(num_nodes >= 0 && num_nodes < (int64_t{1} << 31), "CsrGraph: ", num_nodes,
                      " nodes (int32 indices need [0, 2^31))");
  GEOGRAD_CHECK_SHAPE(static_cast<int64_t>(offsets.size()) == num_nodes + 1 && offsets.front() == 0 &&
                          offsets.back() == static_cast<int64_t>(columns.size()),
                      "CsrGraph: offsets must have N + 1 = ", num_nodes + 1, " entries from 0 to E = ",
                      columns.size(), ", got ", offsets.size(), " entries");
  std::vector<int32_t> rows(columns.size());
  for (int64_t i = 0; i < num_nodes; ++i) {
    GEOGRAD_CHECK_SHAPE(offsets[i] <= offsets[i + 1], "CsrGraph: offsets decrease at row ", i);
    for (int32_t e = offsets[i]; e < offsets[i + 1]; ++e) {
      GEOGRAD_CHECK_SHAPE(columns[e] >= 0 && columns[e] < num_nodes, "CsrGraph: column ", columns[e], " of row ", i,
                          " is outside [0, ", num_nodes, ")");
      GEOGRAD_CHECK_SHAPE(e == offsets[i] || columns[e - 1] < columns[e], "CsrGraph: row ", i,
                          " has columns out of order or repeated (", columns[e - 1], " then ", columns[e], ")");
      rows[e] = static_cast<int32_t>(i);
    }
  }
  check_values(values, static_cast<int64_t>(columns.size()), "CsrGraph");
  // Counting sort of the entries by column; rows ascend within a column because
  // entries are visited in row order.
  std::vector<int32_t> t_offsets(num_nodes + 1, 0), t_entries(columns.size());
  for (int32_t c : columns) ++t_offsets[c + 1];
  for (int64_t j = 0; j < num_nodes; ++j) t_offsets[j + 1] += t_offsets[j];
  std::vector<int32_t> cursor(t_offsets.begin(), t_offsets.end() - 1);
  for (size_t e = 0; e < columns.size(); ++e) t_entries[cursor[columns[e]]++] = static_cast<int32_t>(e);

  auto index = std::make_shared<Index>();
  index->num_nodes = num_nodes;
  index->offsets = int32_tensor(offsets);
  index->columns = int32_tensor(columns);
  index->rows = int32_tensor(rows);
  index->transpose_offsets = int32_tensor(t_offsets);
  index->transpose_entries = int32_tensor(t_entries);
  index_ = std::move(index);
  values_ = std::move(values);
}

CsrGraph CsrGraph::with_values(Tensor values) const {
  check_values(values, num_edges(), "CsrGraph::with_values");
  CsrGraph g = *this;
  g.values_ = std::move(values);
  return g;
}

std::vector<std::pair<int32_t, int32_t>> CsrGraph::edge_list() const {
  std::vector<std::pair<int32_t, int32_t>> out;
  out.reserve(num_edges());
  const int32_t *r = rows().data<int32_t>(), *c = columns().data<int32_t>();
  for (int64_t e = 0; e < num_edges(); ++e) out.emplace_back(r[e], c[e]);
  return out;
}

CsrGraph from_edges(int64_t num_nodes, const std::vector<int32_t>& targets, const std::vector<int32_t>& sources,
                    Tensor values) {
  GEOGRAD_CHECK_SHAPE(targets.size() == sources.size(), "from_edges: ", targets.size(), " targets but ",
                      sources.size(), " sources");
  check_values(values, static_cast<int64_t>(targets.size()), "from_edges");
  std::vector<std::pair<int32_t, int32_t>> edges;
  edges.reserve(targets.size());
  for (size_t e = 0; e < targets.size(); ++e) {
    GEOGRAD_CHECK_SHAPE(targets[e] >= 0 && targets[e] < num_nodes && sources[e] >= 0 && sources[e] < num_nodes,
                        "from_edges: edge ", e, " (", sources[e], " -> ", targets[e], ") leaves [0, ", num_nodes, ")");
    edges.emplace_back(targets[e], sources[e]);
  }
  SortedEdges s = sort_edges(std::move(edges));
  for (size_t k = 1; k < s.edges.size(); ++k)
    GEOGRAD_CHECK_SHAPE(s.edges[k] != s.edges[k - 1], "from_edges: the edge ", s.edges[k].second, " -> ",
                        s.edges[k].first, " is listed twice");
  if (values.defined()) {
    std::vector<int32_t> order(s.order.begin(), s.order.end());
    values = index_select(values.detach(), 0, int32_tensor(order));
  }
  return csr_of_sorted(num_nodes, s.edges, std::move(values));
}

CsrGraph mesh_vertex_graph(int64_t num_vertices, const std::vector<int32_t>& triangles) {
  GEOGRAD_CHECK_SHAPE(triangles.size() % 3 == 0, "mesh_vertex_graph: ", triangles.size(),
                      " face indices are not F x 3");
  std::vector<std::pair<int32_t, int32_t>> edges;
  edges.reserve(triangles.size() * 2);
  for (size_t f = 0; f < triangles.size(); f += 3) {
    for (int k = 0; k < 3; ++k) {
      const int32_t a = triangles[f + k], b = triangles[f + (k + 1) % 3];
      GEOGRAD_CHECK_SHAPE(a >= 0 && a < num_vertices, "mesh_vertex_graph: face ", f / 3, " has vertex ", a,
                          " outside [0, ", num_vertices, ")");
      if (a == b) continue;
      edges.emplace_back(a, b);
      edges.emplace_back(b, a);
    }
  }
  return unique_edges(num_vertices, std::move(edges));
}

CsrGraph knn_graph(const Tensor& index, bool keep_self) {
  GEOGRAD_CHECK_SHAPE(index.defined() && index.dtype() == DType::I32 && index.dim() == 2,
                      "knn_graph: index must be int32 (N, K), got ",
                      index.defined() ? index.shape().str() + " " + dtype_name(index.dtype()) : "undefined");
  const int64_t N = index.size(0), K = index.size(1);
  const int32_t* p = index.data<int32_t>();
  std::vector<std::pair<int32_t, int32_t>> edges;
  edges.reserve(N * K);
  for (int64_t i = 0; i < N; ++i)
    for (int64_t k = 0; k < K; ++k) {
      const int32_t j = p[i * K + k];
      GEOGRAD_CHECK_SHAPE(j >= 0 && j < N, "knn_graph: neighbour ", j, " of point ", i, " is outside [0, ", N, ")");
      if (j != i || keep_self) edges.emplace_back(static_cast<int32_t>(i), j);
    }
  return unique_edges(N, std::move(edges));
}

GraphBatch batch(const std::vector<CsrGraph>& graphs) {
  GraphBatch out;
  out.node_offsets.assign(1, 0);
  int64_t edges = 0;
  const bool valued = !graphs.empty() && graphs.front().values().defined();
  std::vector<Tensor> values;
  for (size_t b = 0; b < graphs.size(); ++b) {
    const CsrGraph& g = graphs[b];
    GEOGRAD_CHECK_SHAPE(g.values().defined() == valued, "batch: graph ", b, (valued ? " has no" : " has"),
                        " edge values, graph 0 ", (valued ? "has" : "has none"));
    if (valued) values.push_back(g.values().detach());
    out.node_offsets.push_back(out.node_offsets.back() + g.num_nodes());
    edges += g.num_edges();
  }
  const int64_t N = out.node_offsets.back();
  GEOGRAD_CHECK_SHAPE(N < (int64_t{1} << 31) && edges < (int64_t{1} << 31), "batch: ", N, " nodes and ", edges,
                      " edges exceed int32 indices");
  std::vector<int32_t> offsets{0}, columns, graph_id;
  offsets.reserve(N + 1), columns.reserve(edges), graph_id.reserve(N);
  for (size_t b = 0; b < graphs.size(); ++b) {
    const int32_t base = static_cast<int32_t>(out.node_offsets[b]), edge_base = offsets.back();
    const int32_t *o = graphs[b].offsets().data<int32_t>(), *c = graphs[b].columns().data<int32_t>();
    for (int64_t i = 0; i < graphs[b].num_nodes(); ++i) {
      offsets.push_back(edge_base + o[i + 1]);
      graph_id.push_back(static_cast<int32_t>(b));
    }
    for (int64_t e = 0; e < graphs[b].num_edges(); ++e) columns.push_back(base + c[e]);
  }
  out.graph = CsrGraph(N, std::move(offsets), std::move(columns), valued ? concat(values, 0) : Tensor());
  out.graph_id = int32_tensor(graph_id);
  return out;
}

}  // namespace geograd::graph
