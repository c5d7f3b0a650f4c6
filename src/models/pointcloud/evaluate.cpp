#include "geograd/models/pointcloud/evaluate.h"

#include <algorithm>
#include <cstring>

#include "geograd/autograd/grad_mode.h"
#include "geograd/core/error.h"
#include "geograd/ops/ops.h"
#include "geograd/points/knn.h"

namespace geograd::models::pointcloud {

Tensor predict(PointNetwork& net, const std::vector<const PointExample*>& examples, const PointModelConfig& c,
               int batch_size) {
  GEOGRAD_CHECK(!examples.empty() && batch_size >= 1, "predict: no clouds or batch size < 1");
  NoGradGuard no_grad;
  net.eval();
  const int64_t n = static_cast<int64_t>(examples.size());
  const Shape shape = c.task == Task::Segmentation ? Shape{n, c.num_points, c.num_classes} : Shape{n, c.num_classes};
  Tensor out = Tensor::empty(shape);
  const int64_t per_cloud = shape.numel() / n;
  for (int64_t b0 = 0; b0 < n; b0 += batch_size) {
    const int64_t b1 = std::min(n, b0 + batch_size);
    const Batch batch = make_batch({examples.begin() + b0, examples.begin() + b1}, c);
    const Tensor probs = softmax(net.forward(batch.input), -1);
    GEOGRAD_CHECK_SHAPE(probs.numel() == (b1 - b0) * per_cloud, "predict: the network returned ", probs.shape().str(),
                        " for ", b1 - b0, " clouds, expected ", per_cloud, " values per cloud");
    std::memcpy(out.data<float>() + b0 * per_cloud, probs.data<float>(), probs.nbytes());
  }
  return out;
}

template <class T>
std::vector<int32_t> nearest_labels(const std::vector<T>& queries, const std::vector<T>& points,
                                    const int32_t* labels) {
  auto to_tensor = [](const std::vector<T>& v) {
    return Tensor::from_vector(std::vector<float>(v.begin(), v.end()), Shape{1, static_cast<int64_t>(v.size() / 3), 3});
  };
  const std::vector<int32_t> nearest =
      points::knn_search(to_tensor(queries), to_tensor(points), 1).index.template to_vector<int32_t>();
  std::vector<int32_t> out(nearest.size());
  for (size_t i = 0; i < nearest.size(); ++i) out[i] = labels[nearest[i]];
  return out;
}
template std::vector<int32_t> nearest_labels(const std::vector<float>&, const std::vector<float>&, const int32_t*);
template std::vector<int32_t> nearest_labels(const std::vector<double>&, const std::vector<double>&, const int32_t*);

namespace {
// MeshCNN's hard face accuracy of one cloud sampled from a labelled mesh (see evaluate.h).
double face_accuracy(const PointExample& ex, const int32_t* predicted) {
  const std::vector<int32_t> faces = nearest_labels(ex.face_centroids, ex.xyz, predicted);
  int64_t right = 0;
  for (size_t f = 0; f < faces.size(); ++f) right += faces[f] == ex.face_labels[f];
  return static_cast<double>(right) / static_cast<double>(faces.size());
}
}  // namespace

std::vector<int32_t> argmax_rows(const Tensor& probs) {
  const int64_t C = probs.size(-1), rows = probs.numel() / C;
  const float* p = probs.data<float>();
  std::vector<int32_t> out(rows);
  for (int64_t i = 0; i < rows; ++i)
    out[i] = static_cast<int32_t>(std::max_element(p + i * C, p + (i + 1) * C) - (p + i * C));
  return out;
}

ClassificationMetrics classification_metrics(const std::vector<int32_t>& predicted, const std::vector<int32_t>& truth,
                                             int num_classes) {
  GEOGRAD_CHECK(predicted.size() == truth.size() && !truth.empty(), "classification_metrics: ", predicted.size(),
                " predictions for ", truth.size(), " labels");
  std::vector<int64_t> seen(num_classes, 0), right(num_classes, 0);
  int64_t correct = 0;
  for (size_t i = 0; i < truth.size(); ++i) {
    GEOGRAD_CHECK(truth[i] >= 0 && truth[i] < num_classes, "classification_metrics: label ", truth[i],
                  " outside the ", num_classes, " classes");
    ++seen[truth[i]];
    if (predicted[i] == truth[i]) ++right[truth[i]], ++correct;
  }
  ClassificationMetrics m;
  m.accuracy = static_cast<double>(correct) / static_cast<double>(truth.size());
  int present = 0;
  for (int c = 0; c < num_classes; ++c)
    if (seen[c] > 0) m.mean_class_accuracy += static_cast<double>(right[c]) / static_cast<double>(seen[c]), ++present;
  m.mean_class_accuracy /= present;
  return m;
}

SegmentationMetrics segmentation_metrics(const std::vector<int32_t>& predicted, const std::vector<int32_t>& truth,
                                         int64_t clouds, int num_classes) {
  GEOGRAD_CHECK(predicted.size() == truth.size() && clouds > 0 && truth.size() % clouds == 0,
                "segmentation_metrics: ", predicted.size(), " predictions for ", truth.size(), " labels of ", clouds,
                " clouds");
  const int64_t n = static_cast<int64_t>(truth.size()) / clouds;
  SegmentationMetrics m;
  int64_t correct = 0;
  std::vector<int64_t> inter(num_classes), uni(num_classes);
  m.cloud_accuracy.resize(clouds);
  for (int64_t s = 0; s < clouds; ++s) {
    const int64_t correct_before = correct;
    std::fill(inter.begin(), inter.end(), 0);
    std::fill(uni.begin(), uni.end(), 0);
    for (int64_t i = s * n; i < (s + 1) * n; ++i) {
      const int32_t p = predicted[i], t = truth[i];
      GEOGRAD_CHECK(t >= 0 && t < num_classes && p >= 0 && p < num_classes, "segmentation_metrics: label outside the ",
                    num_classes, " parts");
      if (p == t) {
        ++correct, ++inter[t], ++uni[t];
      } else {
        ++uni[t], ++uni[p];
      }
    }
    m.cloud_accuracy[s] = static_cast<double>(correct - correct_before) / static_cast<double>(n);
    double iou = 0;
    for (int c = 0; c < num_classes; ++c)
      iou += uni[c] == 0 ? 1.0 : static_cast<double>(inter[c]) / static_cast<double>(uni[c]);
    m.miou += iou / num_classes;
  }
  m.accuracy = static_cast<double>(correct) / static_cast<double>(truth.size());
  m.miou /= static_cast<double>(clouds);
  return m;
}

PointEvalResult evaluate(PointNetwork& net, const std::vector<PointExample>& examples, const PointModelConfig& c,
                         int batch_size) {
  std::vector<const PointExample*> ptrs;
  for (const PointExample& ex : examples) ptrs.push_back(&ex);
  const std::vector<int32_t> predicted = argmax_rows(predict(net, ptrs, c, batch_size));
  std::vector<int32_t> truth;
  for (const PointExample& ex : examples) {
    if (c.task == Task::Segmentation)
      truth.insert(truth.end(), ex.point_labels.begin(), ex.point_labels.end());
    else
      truth.push_back(ex.label);
  }
  PointEvalResult r;
  r.clouds = static_cast<int64_t>(examples.size());
  r.files.resize(r.clouds);
  for (int64_t i = 0; i < r.clouds; ++i) r.files[i].path = examples[i].path;
  if (c.task == Task::Segmentation) {
    const SegmentationMetrics m = segmentation_metrics(predicted, truth, r.clouds, c.num_classes);
    r.accuracy = m.accuracy, r.miou = m.miou;
    r.has_faces = std::all_of(examples.begin(), examples.end(), [](const PointExample& ex) {
      return !ex.face_labels.empty() && ex.face_centroids.size() == 3 * ex.face_labels.size();
    });
    for (int64_t i = 0; i < r.clouds; ++i) {
      FileScore& f = r.files[i];
      f.accuracy = m.cloud_accuracy[i];
      if (!r.has_faces) continue;
      f.face_accuracy = face_accuracy(examples[i], predicted.data() + i * c.num_points);
      r.face_accuracy += f.face_accuracy;
    }
    r.face_accuracy /= static_cast<double>(r.clouds);
  } else {
    const ClassificationMetrics m = classification_metrics(predicted, truth, c.num_classes);
    r.accuracy = m.accuracy, r.mean_class_accuracy = m.mean_class_accuracy;
    for (int64_t i = 0; i < r.clouds; ++i) r.files[i].truth = truth[i], r.files[i].predicted = predicted[i];
  }
  return r;
}

}  // namespace geograd::models::pointcloud
