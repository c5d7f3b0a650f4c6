#include "geograd/models/diffusionnet/evaluate.h"

#include "geograd/autograd/grad_mode.h"
#include "geograd/core/error.h"
#include "geograd/models/pointcloud/evaluate.h"
#include "geograd/ops/ops.h"

namespace geograd::models::diffusionnet {

Tensor predict(DiffusionNet& net, const MeshExample& ex, const ModelConfig& config) {
  NoGradGuard no_grad;
  net.eval();
  return softmax(net.forward(input_features(ex, config), ex.operators, ex.face_index), -1);
}

EvalResult evaluate(DiffusionNet& net, const std::vector<MeshExample>& examples, const ModelConfig& config) {
  EvalResult r;
  r.meshes = static_cast<int64_t>(examples.size());
  int64_t right = 0, total = 0;
  for (const MeshExample& ex : examples) {
    const std::vector<int32_t> predicted = pointcloud::argmax_rows(predict(net, ex, config));
    FileScore score;
    score.path = ex.path;
    if (config.task == Task::Classification) {
      score.truth = ex.label, score.predicted = predicted[0];
      right += predicted[0] == ex.label, total += 1;
    } else {
      GEOGRAD_CHECK(predicted.size() == ex.face_labels.size(), ex.path, ": ", predicted.size(), " predictions for ",
                    ex.face_labels.size(), " labelled faces");
      int64_t file_right = 0;
      for (size_t f = 0; f < predicted.size(); ++f) file_right += predicted[f] == ex.face_labels[f];
      score.accuracy = score.face_accuracy =
          predicted.empty() ? 0.0 : static_cast<double>(file_right) / static_cast<double>(predicted.size());
      right += file_right, total += static_cast<int64_t>(predicted.size());
    }
    r.files.push_back(score);
  }
  r.accuracy = total > 0 ? static_cast<double>(right) / static_cast<double>(total) : 0.0;
  return r;
}

}  // namespace geograd::models::diffusionnet
