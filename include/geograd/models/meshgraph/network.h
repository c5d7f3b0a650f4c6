#pragma once
// A vertex segmenter on mesh vertex graphs, from graph/'s layers:
//   stem    linear (6 -> W), BatchNorm, ReLU
//   blocks  x = ReLU(BatchNorm(conv(x)) + x), then dropout, `blocks` times; conv is
//           GCNConv (W -> W) on D^-1/2 (A + I) D^-1/2, or GATConv (heads of W / heads
//           channels, concatenated) on the graph with self loops
//   head    [x, max of x over the vertices of its mesh] (2W) -> linear (W), BatchNorm,
//           ReLU, dropout -> linear (num_classes): per-vertex logits
// The residual form is DeepGCNs' ResGCN (Li et al., ICCV 2019), which keeps a deep
// stack of isotropic GCN layers from smoothing every vertex to one value; the global
// max is DGCNN's segmentation head. A batch is several meshes as one block-diagonal
// graph (graph::batch); BatchNorm's statistics run over all of its vertices.
#include <memory>
#include <vector>

#include "geograd/graph/csr.h"
#include "geograd/graph/gat_conv.h"
#include "geograd/graph/gcn_conv.h"
#include "geograd/models/meshgraph/config.h"
#include "geograd/nn/linear.h"
#include "geograd/nn/norm.h"

namespace geograd::models::meshgraph {

// Meshes as the network reads them.
struct GraphInput {
  Tensor features;     // (N, 6) float32: every mesh's vertices in turn
  graph::CsrGraph op;  // block-diagonal: block_operator() of each mesh's vertex graph
  Tensor graph_id;     // (N) int32: the mesh of each vertex
  int64_t num_graphs = 0;
};

// What the blocks multiply by, made once per mesh: gcn_norm(graph) for GCN blocks,
// with_self_loops(graph) for GAT blocks.
graph::CsrGraph block_operator(const MeshGraphConfig& config, const graph::CsrGraph& vertex_graph);

class VertexSegmenter : public nn::Module {
 public:
  explicit VertexSegmenter(const MeshGraphConfig& config);
  Tensor forward(const GraphInput& input);  // -> (N, num_classes) logits

  MeshGraphConfig config;

 private:
  std::shared_ptr<nn::Linear> stem_, head_, classifier_;
  std::shared_ptr<nn::BatchNorm> stem_norm_, head_norm_;
  std::vector<std::shared_ptr<graph::GCNConv>> gcn_;
  std::vector<std::shared_ptr<graph::GATConv>> gat_;
  std::vector<std::shared_ptr<nn::BatchNorm>> norms_;
};

}  // namespace geograd::models::meshgraph
