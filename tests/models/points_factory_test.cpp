// make_point_network builds the class each preset names, and the networks take
// the batches the point-model data code makes.
#include <gtest/gtest.h>

#include "geograd/autograd/grad_mode.h"
#include "geograd/core/random.h"
#include "geograd/models/dgcnn/networks.h"
#include "geograd/models/pointcloud/data.h"
#include "geograd/models/pointcloud/config_json.h"
#include "geograd/models/pointcloud/factory.h"
#include "geograd/models/pointcloud/presets.h"
#include "geograd/models/pointnet/pointnet.h"
#include "geograd/models/pointnet/pointnet2.h"
#include "models/points_test_data.h"

using namespace geograd;
using namespace geograd::models;
using namespace geograd::models::pointcloud;

namespace {
PointModelConfig preset_config(const std::string& name, int classes) {
  PointModelConfig c = find_point_preset(name).config;
  c.num_classes = classes;
  return c;
}

template <class Net>
bool is(const std::unique_ptr<PointNetwork>& net) {
  return dynamic_cast<Net*>(net.get()) != nullptr;
}
}  // namespace

TEST(PointFactory, EveryPresetBuildsItsArchitecture) {
  manual_seed(0);
  EXPECT_TRUE(is<dgcnn::DgcnnClassifier>(make_point_network(preset_config("dgcnn-cls", 4))));
  EXPECT_TRUE(is<dgcnn::DgcnnSegmenter>(make_point_network(preset_config("dgcnn-seg", 4))));
  EXPECT_TRUE(is<pointnet::PointNetClassifier>(make_point_network(preset_config("pointnet-cls", 4))));
  EXPECT_TRUE(is<pointnet::PointNetSegmenter>(make_point_network(preset_config("pointnet-seg", 4))));
  EXPECT_TRUE(is<pointnet::PointNet2Classifier>(make_point_network(preset_config("pointnet2-ssg-cls", 4))));
  EXPECT_TRUE(is<pointnet::PointNet2Classifier>(make_point_network(preset_config("pointnet2-msg-cls", 4))));
  EXPECT_TRUE(is<pointnet::PointNet2Segmenter>(make_point_network(preset_config("pointnet2-seg", 4))));
  PointModelConfig bad = preset_config("dgcnn-cls", 4);
  bad.architecture = "pointnet3";
  EXPECT_THROW(make_point_network(bad), Error);
  EXPECT_THROW(parse_task_code("detect"), Error);  // a checkpoint's task is cls or seg, nothing else
}

TEST(PointFactory, NetworksTakeTheBatchesTheDataCodeMakes) {
  Rng rng(1);
  std::vector<PointExample> clouds(2);
  for (int i = 0; i < 2; ++i) {
    clouds[i].xyz = geograd::testing::toy_cloud(i == 1, 32, rng);
    clouds[i].label = i;
    clouds[i].point_labels.assign(32, i);
  }
  for (const char* name : {"dgcnn-cls", "dgcnn-seg", "pointnet-cls", "pointnet-seg"}) {
    PointModelConfig c = preset_config(name, 3);
    c.num_points = 32;
    c.k = 8;
    manual_seed(0);
    auto net = make_point_network(c);
    net->eval();
    NoGradGuard no_grad;
    const Batch b = make_batch({&clouds[0], &clouds[1]}, c);
    const Tensor out = net->forward(b.input);
    EXPECT_EQ(out.shape(), c.task == geograd::models::Task::Classification ? (Shape{2, 3}) : (Shape{2, 32, 3})) << name;
  }
}
