#include "geograd/models/meshcnn/evaluate.h"

#include <algorithm>
#include <cstring>

#include "geograd/autograd/grad_mode.h"
#include "geograd/ops/ops.h"

namespace geograd::models::meshcnn {

Tensor predict(MeshNetwork& net, const std::vector<const MeshInput*>& inputs, int batch_size) {
  GEOGRAD_CHECK(!inputs.empty() && batch_size >= 1, "predict: no meshes or batch size < 1");
  NoGradGuard no_grad;
  net.eval();
  const NetConfig& c = net.config();
  const int64_t n = static_cast<int64_t>(inputs.size());
  Shape out_shape = c.task == Task::Classification ? Shape{n, c.nclasses} : Shape{n, c.ninput_edges, c.nclasses};
  Tensor out = Tensor::empty(out_shape);
  const int64_t per_mesh = out_shape.numel() / n;
  for (int64_t b0 = 0; b0 < n; b0 += batch_size) {
    const int64_t b1 = std::min(n, b0 + batch_size);
    const MeshBatch batch = make_batch({inputs.begin() + b0, inputs.begin() + b1}, c.ninput_edges);
    const Tensor probs = softmax(net.forward(batch.x, batch.meshes), -1);
    std::memcpy(out.data<float>() + b0 * per_mesh, probs.data<float>(), probs.nbytes());
  }
  return out;
}

std::vector<int32_t> face_predictions(const float* edge_probs, int64_t nclasses, const std::vector<int32_t>& fe) {
  std::vector<int32_t> out(fe.size() / 3);
  std::vector<double> score(nclasses);
  for (size_t f = 0; f < out.size(); ++f) {
    std::fill(score.begin(), score.end(), 0.0);
    for (int k = 0; k < 3; ++k)
      for (int64_t c = 0; c < nclasses; ++c) score[c] += edge_probs[fe[3 * f + k] * nclasses + c];
    out[f] = static_cast<int32_t>(std::max_element(score.begin(), score.end()) - score.begin());
  }
  return out;
}

std::vector<int32_t> face_truth(const std::vector<int32_t>& labels, const std::vector<int32_t>& fe) {
  std::vector<int32_t> out(fe.size() / 3);
  for (size_t f = 0; f < out.size(); ++f) {
    int32_t l[3] = {labels[fe[3 * f]], labels[fe[3 * f + 1]], labels[fe[3 * f + 2]]};
    std::sort(l, l + 3);
    out[f] = l[1] == l[2] ? l[1] : l[0];  // a repeated label wins; all different: the smallest
  }
  return out;
}

EvalResult evaluate(MeshNetwork& net, const MeshSplit& split, int batch_size) {
  std::vector<const MeshInput*> inputs;
  for (const MeshExample& ex : split.examples()) inputs.push_back(&ex.clean);
  const Tensor probs = predict(net, inputs, batch_size);
  const NetConfig& c = net.config();
  const int64_t C = c.nclasses;
  const float* p = probs.data<float>();
  EvalResult r;
  r.meshes = split.size();
  r.files.resize(r.meshes);
  for (int64_t i = 0; i < r.meshes; ++i) r.files[i].path = split[i].path;
  if (c.task == Task::Classification) {
    int64_t correct = 0;
    for (int64_t i = 0; i < r.meshes; ++i) {
      FileScore& f = r.files[i];
      f.truth = split[i].label;
      f.predicted = static_cast<int32_t>(std::max_element(p + i * C, p + (i + 1) * C) - (p + i * C));
      correct += f.predicted == f.truth;
    }
    r.accuracy = static_cast<double>(correct) / r.meshes;
    return r;
  }
  r.has_soft = std::all_of(split.examples().begin(), split.examples().end(),
                           [](const MeshExample& ex) { return !ex.soft_labels.empty(); });
  for (int64_t i = 0; i < r.meshes; ++i) {
    const MeshExample& ex = split[i];
    const float* mp = p + i * c.ninput_edges * C;
    const int64_t E = ex.clean.num_edges;
    double soft = 0;
    int64_t hard = 0;
    for (int64_t e = 0; e < E; ++e) {
      const int64_t pred = std::max_element(mp + e * C, mp + (e + 1) * C) - (mp + e * C);
      hard += pred == ex.edge_labels[e];
      if (!ex.soft_labels.empty() && pred < ex.soft_columns)
        soft += ex.soft_labels[e * ex.soft_columns + pred] ? ex.edge_areas[e] : 0.0;
    }
    const double hard_accuracy = static_cast<double>(hard) / E;
    r.soft_accuracy += soft;
    r.edge_accuracy += hard_accuracy;
    const std::vector<int32_t> fp = face_predictions(mp, C, ex.face_edges);
    const std::vector<int32_t> ft = face_truth(ex.edge_labels, ex.face_edges);
    int64_t fc = 0;
    for (size_t f = 0; f < fp.size(); ++f) fc += fp[f] == ft[f];
    FileScore& file = r.files[i];
    file.accuracy = r.has_soft ? soft : hard_accuracy;
    file.face_accuracy = static_cast<double>(fc) / std::max<size_t>(fp.size(), 1);
    r.face_accuracy += file.face_accuracy;
  }
  r.soft_accuracy /= r.meshes;
  r.edge_accuracy /= r.meshes;
  r.face_accuracy /= r.meshes;
  r.accuracy = r.has_soft ? r.soft_accuracy : r.edge_accuracy;
  return r;
}

}  // namespace geograd::models::meshcnn
