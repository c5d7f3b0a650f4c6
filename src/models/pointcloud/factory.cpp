#include "geograd/models/pointcloud/factory.h"

#include "geograd/core/error.h"
#include "geograd/models/dgcnn/networks.h"
#include "geograd/models/pointcloud/config_json.h"
#include "geograd/models/pointnet/pointnet.h"
#include "geograd/models/pointnet/pointnet2.h"

namespace geograd::models::pointcloud {

std::unique_ptr<PointNetwork> make_point_network(const PointModelConfig& c) {
  const std::string family = architecture_family(c.architecture);  // throws for an unknown name
  const bool cls = c.task == Task::Classification;
  if (family == "dgcnn") {
    if (cls) return std::make_unique<dgcnn::DgcnnClassifier>(c);
    return std::make_unique<dgcnn::DgcnnSegmenter>(c);
  }
  if (family == "pointnet") {
    if (cls) return std::make_unique<pointnet::PointNetClassifier>(c);
    return std::make_unique<pointnet::PointNetSegmenter>(c);
  }
  // pointnet2_ssg / pointnet2_msg: the classifier reads the variant from config.architecture.
  if (cls) return std::make_unique<pointnet::PointNet2Classifier>(c);
  return std::make_unique<pointnet::PointNet2Segmenter>(c);
}

}  // namespace geograd::models::pointcloud
