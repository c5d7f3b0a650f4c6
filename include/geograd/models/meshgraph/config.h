#pragma once
// The configuration of a vertex-segmentation network on a mesh's vertex graph
// (models/meshgraph/network.h), stored as JSON in its checkpoint's metadata so
// one file rebuilds the network, and the presets that train one.
#include <string>
#include <vector>

#include "geograd/models/pointcloud/presets.h"

namespace geograd::models::meshgraph {

struct MeshGraphConfig {
  std::string architecture;  // "meshgraph_gcn" (GCNConv blocks) or "meshgraph_gat" (GATConv blocks)
  int num_classes = 0;       // part labels
  int input_features = 6;    // per vertex: xyz (unit sphere) and the unit normal
  int width = 128;           // channels of every block
  int blocks = 8;            // residual graph-convolution blocks
  int heads = 4;             // GAT: heads per block, concatenated (width / heads channels each)
  double dropout = 0.2;      // after every block and in the head, in training
};

// The architecture names a checkpoint of this family may hold.
const std::vector<std::string>& meshgraph_architectures();
bool uses_attention(const MeshGraphConfig& config);  // GAT blocks (else GCN)

std::string to_json(const MeshGraphConfig& config);
// Every field is required and bounded; throws geograd::Error naming the field.
MeshGraphConfig config_from_json(const std::string& json);

// How a preset trains: Adam with a step decay (lr * gamma every step_size
// epochs), rotations of the training meshes drawn fresh every epoch.
struct MeshGraphRecipe {
  double lr = 1e-3, weight_decay = 0;
  int step_size = 50;
  double gamma = 0.5;
  int epochs = 200, batch_size = 8;
  pointcloud::Rotation rotation = pointcloud::Rotation::So3;
};

struct MeshGraphPreset {
  std::string name, summary;
  MeshGraphConfig config;  // num_classes is filled from the data
  MeshGraphRecipe recipe;
};

const std::vector<MeshGraphPreset>& meshgraph_presets();
// Throws geograd::Error listing the known names.
const MeshGraphPreset& find_meshgraph_preset(const std::string& name);

}  // namespace geograd::models::meshgraph
