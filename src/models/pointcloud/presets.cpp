#include "geograd/models/pointcloud/presets.h"

#include "geograd/core/error.h"
#include "geograd/models/find_named.h"
#include "geograd/models/pointcloud/config_json.h"

namespace geograd::models::pointcloud {

namespace {

// DGCNN calls scheduler.step() at the start of each epoch, so its epoch e trains
// at lr(e) where ours (torch's current idiom) trains at lr(e - 1): one epoch of shift.
PointPreset dgcnn(Task task) {
  PointPreset p;
  p.name = std::string("dgcnn-") + task_code(task);
  p.summary = "DGCNN (EdgeConv, k = 20) " + std::string(task == Task::Classification ? "classifier" : "part segmenter");
  p.reference = task == Task::Classification
                    ? "WangYueFt/dgcnn pytorch/main.py: SGD lr 0.1 (lr x 100), momentum 0.9, wd 1e-4, cosine to 1e-3 "
                      "over 250 epochs, batch 32, label smoothing 0.2, per-axis scale U[2/3, 3/2] + translate "
                      "U[-0.2, 0.2] + shuffle"
                    : "antao97/dgcnn.pytorch main_semseg_s3dis.py: SGD lr 0.1 (lr x 100), momentum 0.9, wd 1e-4, "
                      "cosine to 1e-3 over 100 epochs, batch 32, no label smoothing, shuffled points, no other "
                      "augmentation";
  p.config.architecture = "dgcnn";
  p.config.task = task;
  p.config.num_points = task == Task::Classification ? 1024 : 2048;
  p.config.k = 20;
  p.config.emb_dims = 1024;
  p.config.dropout = 0.5;
  PointRecipe& r = p.recipe;
  r.optimizer = "sgd";
  r.lr = 0.1;
  r.momentum = 0.9;
  r.weight_decay = 1e-4;
  r.schedule = "cosine";
  r.eta_min = 1e-3;
  r.epochs = task == Task::Classification ? 250 : 100;
  r.batch_size = 32;
  r.augment.shuffle = true;
  if (task == Task::Classification) {
    r.label_smoothing = 0.2;
    r.augment.scale_lo = 2.0 / 3.0;
    r.augment.scale_hi = 3.0 / 2.0;
    r.augment.scale_per_axis = true;
    r.augment.translate = 0.2;
  }
  return p;
}

PointPreset pointnet(Task task) {
  PointPreset p;
  p.name = std::string("pointnet-") + task_code(task);
  p.summary = "PointNet (input and 64x64 feature T-Nets) " + std::string(task == Task::Classification ? "classifier" : "segmenter");
  p.reference = task == Task::Classification
                    ? "charlesq34/pointnet train.py: Adam 1e-3, batch 32, 250 epochs, lr x 0.7 every 200k samples "
                      "(about 20 ModelNet40 epochs, here every 20 epochs) floored at 1e-5, up-axis rotation + jitter "
                      "N(0, 0.01^2) clipped 0.05; BatchNorm momentum a constant 0.1 as fxia22/pointnet.pytorch "
                      "(the peer it is compared with), where the TF code decays it from 0.5"
                    : "charlesq34/pointnet part_seg/train.py: Adam 1e-3, batch 32, 200 epochs, lr x 0.5 every 20 "
                      "epochs floored at 1e-5, 2048 points; augmentation and BatchNorm momentum as the classifier's";
  p.config.architecture = "pointnet";
  p.config.task = task;
  p.config.num_points = task == Task::Classification ? 1024 : 2048;
  p.config.dropout = 0.3;  // keep_prob 0.7
  p.config.feature_transform = true;
  p.config.regularizer_weight = 0.001;
  PointRecipe& r = p.recipe;
  r.optimizer = "adam";
  r.lr = 1e-3;
  r.schedule = "step";
  r.step_size = 20;
  r.gamma = task == Task::Classification ? 0.7 : 0.5;
  r.lr_floor = 1e-5;
  r.epochs = task == Task::Classification ? 250 : 200;
  r.batch_size = 32;
  r.augment.rotation = Rotation::Up;
  r.augment.jitter_sigma = 0.01;
  r.augment.jitter_clip = 0.05;
  return p;
}

PointPreset pointnet2(const std::string& architecture, Task task) {
  PointPreset p;
  const bool msg = architecture == "pointnet2_msg";
  p.name = task == Task::Classification ? std::string("pointnet2-") + (msg ? "msg" : "ssg") + "-cls" : "pointnet2-seg";
  p.summary = std::string("PointNet++ ") + (msg ? "MSG" : "SSG") + (task == Task::Classification ? " classifier" : " part segmenter");
  p.reference = task == Task::Classification
                    ? "yanx27/Pointnet_Pointnet2_pytorch train_classification.py: Adam 1e-3, wd 1e-4, StepLR(20, "
                      "0.7), 200 epochs, batch 24; augmentation scale U[0.8, 1.25] + shift U[-0.1, 0.1] (as "
                      "charlesq34/pointnet2) + jitter N(0, 0.01^2) clipped 0.05"
                    : "yanx27/Pointnet_Pointnet2_pytorch train_partseg.py: Adam 1e-3, wd 1e-4, lr x 0.5 every 20 "
                      "epochs floored at 1e-5, BatchNorm momentum 0.1 x 0.5 every 20 epochs floored at 0.01, "
                      "Xavier-normal set abstractions, 251 epochs, batch 16, 2048 points, scale U[0.8, 1.25] + "
                      "shift U[-0.1, 0.1]";
  p.config.architecture = architecture;
  p.config.task = task;
  p.config.num_points = task == Task::Classification ? 1024 : 2048;
  p.config.dropout = msg ? 0.6 : 0.5;  // keep_prob 0.4 (MSG) / 0.5 (SSG)
  PointRecipe& r = p.recipe;
  r.optimizer = "adam";
  r.lr = 1e-3;
  r.weight_decay = 1e-4;
  r.schedule = "step";
  r.step_size = 20;
  r.gamma = task == Task::Classification ? 0.7 : 0.5;
  r.lr_floor = task == Task::Classification ? 0.0 : 1e-5;
  r.epochs = task == Task::Classification ? 200 : 251;
  r.batch_size = task == Task::Classification ? 24 : 16;
  r.augment.scale_lo = 0.8;
  r.augment.scale_hi = 1.25;
  r.augment.translate = 0.1;
  if (task == Task::Classification) {
    r.augment.jitter_sigma = 0.01;
    r.augment.jitter_clip = 0.05;
  } else {
    r.bn_momentum_gamma = 0.5;
    r.xavier_set_abstractions = true;
  }
  return p;
}

}  // namespace

const std::vector<PointPreset>& point_presets() {
  static const std::vector<PointPreset> all = {
      dgcnn(Task::Classification),
      dgcnn(Task::Segmentation),
      pointnet(Task::Classification),
      pointnet(Task::Segmentation),
      pointnet2("pointnet2_ssg", Task::Classification),
      pointnet2("pointnet2_msg", Task::Classification),
      pointnet2("pointnet2_ssg", Task::Segmentation),
  };
  return all;
}

Rotation parse_rotation(const std::string& name) {
  if (name == "none") return Rotation::None;
  if (name == "up") return Rotation::Up;
  GEOGRAD_CHECK(name == "so3", "unknown rotation '", name, "' (none, up or so3)");
  return Rotation::So3;
}

const PointPreset& find_point_preset(const std::string& name) {
  return find_named(point_presets(), name, "point-model preset");
}

}  // namespace geograd::models::pointcloud
