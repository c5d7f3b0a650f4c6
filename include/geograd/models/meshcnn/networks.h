#pragma once
// The two MeshCNN networks (the reference's models/networks.py), channels-last:
//   MeshClassifier (mconvnet): per level MResConv -> norm -> ReLU -> MeshPool;
//       global mean over the last level's edges; fc1 -> ReLU -> fc2.
//   MeshSegmenter (meshunet): DownConvs with pools (the pool input is kept as the
//       skip), UpConvs with unpool + concat, a final UpConv without either.
// Both take x (B, E, 5) normalised features padded to ninput_edges and the level-0
// topologies of the B meshes; pooling builds the coarser ones on the fly (the
// inputs are never changed, so a batch's topologies are reusable).
#include <memory>
#include <vector>

#include "geograd/mesh/mesh_topology.h"
#include "geograd/models/meshcnn/blocks.h"
#include "geograd/models/meshcnn/config.h"
#include "geograd/nn/linear.h"

namespace geograd::models::meshcnn {

class MeshNetwork : public nn::Module {
 public:
  explicit MeshNetwork(NetConfig config) : config_(std::move(config)) {}
  // Classification: (B, nclasses) logits; segmentation: (B, ninput_edges, nclasses).
  virtual Tensor forward(const Tensor& x, const std::vector<mesh::MeshTopology>& meshes) const = 0;
  const NetConfig& config() const { return config_; }

 protected:
  NetConfig config_;
};

class MeshClassifier : public MeshNetwork {
 public:
  explicit MeshClassifier(NetConfig config);
  Tensor forward(const Tensor& x, const std::vector<mesh::MeshTopology>& meshes) const override;

 private:
  std::vector<std::shared_ptr<MResConv>> convs_;
  std::vector<std::shared_ptr<nn::NormLayer>> norms_;  // null for NormKind::None
  std::shared_ptr<nn::Linear> fc1_, fc2_;
};

class MeshSegmenter : public MeshNetwork {
 public:
  explicit MeshSegmenter(NetConfig config);
  Tensor forward(const Tensor& x, const std::vector<mesh::MeshTopology>& meshes) const override;

 private:
  std::vector<std::shared_ptr<DownConv>> down_;
  std::vector<std::shared_ptr<UpConv>> up_;  // the last one is the final conv (no unpool, no skip)
};

// Builds the network the config describes (classifier or U-Net).
std::unique_ptr<MeshNetwork> make_network(const NetConfig& config);

}  // namespace geograd::models::meshcnn
