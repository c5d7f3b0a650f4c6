#pragma once
// Dense views of small graphs for the graph tests.
#include <vector>

#include "geograd/graph/csr.h"

namespace geograd::graph::testing {

// The N x N matrix of g (row-major, float64): entry (row, column) = its value,
// or 1 where g has no values; a (E, H) graph gives head `head`.
inline std::vector<double> dense(const CsrGraph& g, int64_t head = 0) {
  const int64_t N = g.num_nodes();
  std::vector<double> m(N * N, 0.0);
  std::vector<double> v;
  const int64_t H = g.values().defined() && g.values().dim() == 2 ? g.values().size(1) : 1;
  if (g.values().defined()) v = g.values().to(DType::F64).to_vector<double>();
  const auto edges = g.edge_list();
  for (size_t e = 0; e < edges.size(); ++e)
    m[edges[e].first * N + edges[e].second] = v.empty() ? 1.0 : v[e * H + head];
  return m;
}

}  // namespace geograd::graph::testing
