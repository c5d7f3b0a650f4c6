#include "geograd/models/meshcnn/networks.h"

#include "geograd/mesh/mesh_pool.h"
#include "geograd/mesh/mesh_unpool.h"
#include "geograd/nn/init.h"
#include "geograd/ops/ops.h"

namespace geograd::models::meshcnn {

MeshClassifier::MeshClassifier(NetConfig config) : MeshNetwork(std::move(config)) {
  const NetConfig& c = config_;
  GEOGRAD_CHECK(c.pool_res.size() == c.ncf.size(), "MeshCNN classifier: ", c.ncf.size(), " levels need as many pool "
                "resolutions, got ", c.pool_res.size());
  int64_t in = mesh::kEdgeFeatureChannels;
  for (size_t i = 0; i < c.ncf.size(); ++i) {
    const std::string idx = std::to_string(i);
    convs_.push_back(register_module("conv" + idx, std::make_shared<MResConv>(in, c.ncf[i], c.resblocks)));
    std::shared_ptr<nn::NormLayer> norm;
    if (c.norm == NormKind::Group) norm = std::make_shared<nn::GroupNorm>(c.num_groups, c.ncf[i]);
    if (c.norm == NormKind::Batch) norm = std::make_shared<nn::BatchNorm>(c.ncf[i]);
    if (norm) register_module("norm" + idx, norm);
    norms_.push_back(norm);
    in = c.ncf[i];
  }
  // Linear layers: weights N(0, 0.02) as the reference's init; biases keep torch's default.
  fc1_ = register_module("fc1", std::make_shared<nn::Linear>(in, c.fc_n));
  fc2_ = register_module("fc2", std::make_shared<nn::Linear>(c.fc_n, c.nclasses));
  for (auto* fc : {fc1_.get(), fc2_.get()}) nn::init::normal(fc->weight, 0.0, 0.02);
}

Tensor MeshClassifier::forward(const Tensor& input, const std::vector<mesh::MeshTopology>& meshes) const {
  Tensor x = input;
  std::vector<mesh::MeshTopology> level = meshes;
  const mesh::PoolOptions pool_opt{config_.pool_mode};
  for (size_t i = 0; i < convs_.size(); ++i) {
    x = convs_[i]->forward(x, mesh::gemm_table(level, x.size(1)));
    x = norms_[i] ? norms_[i]->forward(x, NormFusion{Tensor(), true}) : relu(x);
    mesh::PoolResult pooled = mesh::mesh_pool(x, level, config_.pool_res[i], pool_opt);
    x = pooled.x;
    level = std::move(pooled.meshes);
  }
  return fc2_->forward(relu(fc1_->forward(mean(x, {1}))));
}

MeshSegmenter::MeshSegmenter(NetConfig config) : MeshNetwork(std::move(config)) {
  const NetConfig& c = config_;
  GEOGRAD_CHECK(c.ncf.size() >= 2 && c.pool_res.size() + 1 == c.ncf.size(), "MeshCNN U-Net: ", c.ncf.size(),
                " levels need ", c.ncf.size() - 1, " pool resolutions, got ", c.pool_res.size());
  auto encoder = register_module("encoder", std::make_shared<nn::ModuleList>());
  auto decoder = register_module("decoder", std::make_shared<nn::ModuleList>());
  int64_t in = mesh::kEdgeFeatureChannels;
  for (int64_t ch : c.ncf) {
    down_.push_back(encoder->emplace_back<DownConv>(in, ch, c.resblocks));
    in = ch;
  }
  for (size_t i = c.ncf.size() - 1; i > 0; --i)
    up_.push_back(decoder->emplace_back<UpConv>(c.ncf[i], c.ncf[i - 1], c.resblocks, true));
  up_.push_back(decoder->emplace_back<UpConv>(c.ncf[0], c.nclasses, c.resblocks, false));
}

Tensor MeshSegmenter::forward(const Tensor& input, const std::vector<mesh::MeshTopology>& meshes) const {
  struct Level {
    Tensor gemm, skip;
    std::vector<std::shared_ptr<const mesh::PoolHistory>> history;
    int64_t rows = 0;
  };
  std::vector<Level> levels;
  Tensor x = input;
  std::vector<mesh::MeshTopology> topo = meshes;
  const mesh::PoolOptions pool_opt{config_.pool_mode};
  Tensor gemm = mesh::gemm_table(topo, x.size(1));
  for (size_t i = 0; i < down_.size(); ++i) {
    x = down_[i]->forward(x, gemm);
    if (i < config_.pool_res.size()) {
      mesh::PoolResult pooled = mesh::mesh_pool(x, topo, config_.pool_res[i], pool_opt);
      levels.push_back({gemm, x, pooled.history, x.size(1)});
      gemm = pooled.gemm();
      x = pooled.x;
      topo = std::move(pooled.meshes);
    }
  }
  for (size_t i = 0; i + 1 < up_.size(); ++i) {
    const Level& fine = levels[levels.size() - 1 - i];
    mesh::UnpoolResult unpooled = mesh::mesh_unpool(up_[i]->up(x, gemm), fine.history, fine.rows);
    gemm = fine.gemm;
    x = up_[i]->forward(concat({unpooled.x, fine.skip}, 2), gemm);
  }
  const UpConv& last = *up_.back();
  return last.forward(last.up(x, gemm), gemm);
}

std::unique_ptr<MeshNetwork> make_network(const NetConfig& config) {
  if (config.task == Task::Classification) return std::make_unique<MeshClassifier>(config);
  return std::make_unique<MeshSegmenter>(config);
}

}  // namespace geograd::models::meshcnn
