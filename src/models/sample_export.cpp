#include "geograd/models/sample_export.h"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "geograd/core/error.h"
#include "geograd/io/safetensors.h"
#include "geograd/models/pointcloud/config_json.h"
#include "geograd/models/pointcloud/data.h"

namespace geograd::models {

using pointcloud::CloudOptions;
using pointcloud::PointExample;

SampleSummary write_sampled_dataset(const SampleRequest& req) {
  CloudOptions o;
  o.num_points = req.num_points;
  o.seed = req.seed;
  const Dataset train_list = list_point_split(req.data_dir, "train", req.task);
  const Dataset test_list = list_point_split(req.data_dir, "test", req.task);
  GEOGRAD_CHECK(!train_list.samples.empty() || !test_list.samples.empty(), req.data_dir, ": no files found");
  std::vector<PointExample> all = pointcloud::load_split(train_list, req.task, o);
  const std::vector<PointExample> test = pointcloud::load_split(test_list, req.task, o);
  all.insert(all.end(), test.begin(), test.end());
  const int64_t S = static_cast<int64_t>(all.size()), N = req.num_points;
  const bool seg = req.task == Task::Segmentation;
  const bool normals = std::all_of(all.begin(), all.end(), [](const PointExample& e) { return !e.normals.empty(); });

  io::TensorFile file;
  Tensor points = Tensor::empty({S, N, 3}), labels = seg ? Tensor::empty({S, N}, DType::I32) : Tensor::empty({S}, DType::I32);
  Tensor split = Tensor::empty({S}, DType::I32), nrm = normals ? Tensor::empty({S, N, 3}) : Tensor();
  nlohmann::json names = nlohmann::json::array();
  for (int64_t s = 0; s < S; ++s) {
    const PointExample& e = all[s];
    std::copy(e.xyz.begin(), e.xyz.end(), points.data<float>() + s * N * 3);
    if (normals) std::copy(e.normals.begin(), e.normals.end(), nrm.data<float>() + s * N * 3);
    if (seg)
      std::copy(e.point_labels.begin(), e.point_labels.end(), labels.data<int32_t>() + s * N);
    else
      labels.data<int32_t>()[s] = e.label;
    split.data<int32_t>()[s] = s < static_cast<int64_t>(train_list.samples.size()) ? 0 : 1;
    names.push_back(e.name);
  }
  file.tensors = {{"points", points}, {"labels", labels}, {"split", split}};
  if (normals) file.tensors["normals"] = nrm;
  file.metadata = {{"task", pointcloud::task_code(req.task)},
                   {"num_points", std::to_string(N)},
                   {"seed", std::to_string(req.seed)},
                   {"classes", nlohmann::json(train_list.classes).dump()},
                   {"names", names.dump()},
                   {"root", req.data_dir},
                   {"protocol", "geograd models/pointcloud/data.h: meshes sampled area-weighted with seed "
                                "file_seed(seed, name), point files' first num_points rows; centred at the "
                                "centroid and scaled into the unit sphere; seg labels: majority of a face's edge "
                                "labels, carried to the points drawn on it"}};
  io::write_safetensors(req.out_path, file);
  return {static_cast<int64_t>(train_list.samples.size()), static_cast<int64_t>(test.size()),
          static_cast<int64_t>(train_list.classes.size())};
}

}  // namespace geograd::models
