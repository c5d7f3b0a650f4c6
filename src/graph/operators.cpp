#include "geograd/graph/operators.h"

#include <cmath>

namespace geograd::graph {

namespace {

// The graph's weights as float64 (1 without values).
std::vector<double> weights_of(const CsrGraph& g) {
  if (!g.values().defined()) return std::vector<double>(g.num_edges(), 1.0);
  GEOGRAD_CHECK_SHAPE(g.values().dim() == 1, "graph operators: edge weights must be (E), got ",
                      g.values().shape().str());
  return g.values().to(DType::F64).to_vector<double>();
}

// The graph's entries, minus its self loops and plus a loop on every node when
// `loops`, each with weight(entry or -1 for a new loop, row): CSR order kept.
template <class Weight>
CsrGraph rebuilt(const CsrGraph& g, bool loops, DType dtype, bool valued, const Weight& weight) {
  const int64_t N = g.num_nodes();
  const int32_t *off = g.offsets().data<int32_t>(), *col = g.columns().data<int32_t>();
  std::vector<int32_t> offsets{0}, columns;
  std::vector<double> values;
  offsets.reserve(N + 1), columns.reserve(g.num_edges() + (loops ? N : 0));
  for (int64_t i = 0; i < N; ++i) {
    bool looped = !loops;
    for (int32_t e = off[i]; e < off[i + 1]; ++e) {
      if (col[e] == i) continue;
      if (!looped && col[e] > i) {
        columns.push_back(static_cast<int32_t>(i)), values.push_back(weight(-1, i)), looped = true;
      }
      columns.push_back(col[e]), values.push_back(weight(e, i));
    }
    if (!looped) columns.push_back(static_cast<int32_t>(i)), values.push_back(weight(-1, i));
    offsets.push_back(static_cast<int32_t>(columns.size()));
  }
  Tensor v;
  if (valued) v = Tensor::from_vector(values, Shape{static_cast<int64_t>(values.size())}).to(dtype);
  return CsrGraph(N, std::move(offsets), std::move(columns), v);
}

std::vector<double> inverse_sqrt(std::vector<double> deg) {
  for (double& d : deg) d = d > 0 ? 1.0 / std::sqrt(d) : 0.0;
  return deg;
}

DType dtype_for(const CsrGraph& g, DType fallback) { return g.values().defined() ? g.values().dtype() : fallback; }

}  // namespace

CsrGraph gcn_norm(const CsrGraph& graph, DType dtype) {
  const std::vector<double> w = weights_of(graph);
  const int64_t N = graph.num_nodes();
  const int32_t *off = graph.offsets().data<int32_t>(), *col = graph.columns().data<int32_t>();
  // A present loop keeps its weight, a missing one weighs 1.
  std::vector<double> loop(N, 1.0), deg(N, 0.0);
  for (int64_t i = 0; i < N; ++i)
    for (int32_t e = off[i]; e < off[i + 1]; ++e) {
      if (col[e] == i) loop[i] = w[e];
      else deg[i] += w[e];
    }
  for (int64_t i = 0; i < N; ++i) deg[i] += loop[i];
  const std::vector<double> dinv = inverse_sqrt(std::move(deg));
  return rebuilt(graph, true, dtype_for(graph, dtype), true, [&](int64_t e, int64_t i) {
    return e < 0 ? dinv[i] * loop[i] * dinv[i] : dinv[i] * w[e] * dinv[col[e]];
  });
}

CsrGraph scaled_laplacian(const CsrGraph& graph, double lambda_max, DType dtype) {
  GEOGRAD_CHECK(lambda_max > 0 && std::isfinite(lambda_max), "scaled_laplacian: lambda_max must be positive, got ",
                lambda_max);
  const std::vector<double> w = weights_of(graph);
  const int64_t N = graph.num_nodes();
  const int32_t *off = graph.offsets().data<int32_t>(), *col = graph.columns().data<int32_t>();
  std::vector<double> deg(N, 0.0);
  for (int64_t i = 0; i < N; ++i)
    for (int32_t e = off[i]; e < off[i + 1]; ++e)
      if (col[e] != i) deg[i] += w[e];
  const std::vector<double> dinv = inverse_sqrt(std::move(deg));
  const double scale = 2.0 / lambda_max, diagonal = scale - 1.0;
  return rebuilt(graph, diagonal != 0.0, dtype_for(graph, dtype), true, [&](int64_t e, int64_t i) {
    return e < 0 ? diagonal : -scale * dinv[i] * w[e] * dinv[col[e]];
  });
}

CsrGraph with_self_loops(const CsrGraph& graph) {
  return rebuilt(graph, true, DType::F32, false, [](int64_t, int64_t) { return 0.0; });
}

}  // namespace geograd::graph
