#pragma once
// The normalised operators the graph convolutions multiply by, computed once per
// graph (PyTorch Geometric recomputes them in every forward unless cached). Edge
// weights are the graph's values (E), or 1 where it has none; the results carry no
// gradient to them. Degrees are row sums (the weights of each node's incoming
// edges), as PyG's gcn_norm; ChebConv's get_laplacian sums the outgoing edges
// instead, the same on the symmetric graphs of meshes.
#include "geograd/graph/csr.h"

namespace geograd::graph {

// GCN's D^-1/2 (A + I) D^-1/2 (Kipf and Welling), D the row sums of A + I: a self
// loop of weight 1 is added to every node without one (one already present keeps
// its weight, PyG's add_remaining_self_loops). dtype: of the values made when the
// graph has none.
CsrGraph gcn_norm(const CsrGraph& graph, DType dtype = DType::F32);

// ChebConv's scaled Laplacian 2 L / lambda_max - I with L = I - D^-1/2 A D^-1/2
// (self loops of the graph ignored, nodes without edges get D^-1/2 = 0). With
// PyG's lambda_max = 2 for the symmetric normalisation it is -D^-1/2 A D^-1/2 and
// has no diagonal; otherwise every node gets a loop of 2 / lambda_max - 1.
CsrGraph scaled_laplacian(const CsrGraph& graph, double lambda_max = 2.0, DType dtype = DType::F32);

// The graph's edges without self loops, and a loop on every node (GATConv's
// remove_self_loops + add_self_loops); no values.
CsrGraph with_self_loops(const CsrGraph& graph);

}  // namespace geograd::graph
