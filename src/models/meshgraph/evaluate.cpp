#include "geograd/models/meshgraph/evaluate.h"

#include <algorithm>

#include "geograd/autograd/grad_mode.h"
#include "geograd/core/error.h"
#include "geograd/ops/activation.h"

namespace geograd::models::meshgraph {

std::vector<std::vector<float>> predict(VertexSegmenter& net, const std::vector<const MeshGraphExample*>& examples,
                                        int batch_size) {
  GEOGRAD_CHECK(batch_size >= 1, "predict: batch size must be at least 1, got ", batch_size);
  NoGradGuard no_grad;
  net.eval();
  const int64_t n = static_cast<int64_t>(examples.size()), C = net.config.num_classes;
  std::vector<std::vector<float>> out(n);
  for (int64_t b0 = 0; b0 < n; b0 += batch_size) {
    const int64_t b1 = std::min(n, b0 + batch_size);
    const GraphBatch batch = make_graph_batch({examples.begin() + b0, examples.begin() + b1});
    const Tensor probs = softmax(net.forward(batch.input), -1);
    const float* p = probs.data<float>();
    for (int64_t b = b0; b < b1; ++b) {
      const int64_t V = examples[b]->num_vertices();
      out[b].assign(p, p + V * C);
      p += V * C;
    }
  }
  return out;
}

std::vector<int32_t> face_predictions(const std::vector<float>& probs, int C, const std::vector<int32_t>& faces) {
  std::vector<int32_t> out(faces.size() / 3);
  for (size_t f = 0; f < out.size(); ++f) {
    int32_t best = 0;
    float best_sum = -1;
    for (int32_t c = 0; c < C; ++c) {
      float s = 0;
      for (int k = 0; k < 3; ++k) s += probs[static_cast<size_t>(faces[3 * f + k]) * C + c];
      if (s > best_sum) best = c, best_sum = s;
    }
    out[f] = best;
  }
  return out;
}

MeshGraphEvalResult evaluate(VertexSegmenter& net, const std::vector<MeshGraphExample>& examples, int batch_size) {
  std::vector<const MeshGraphExample*> pointers;
  for (const MeshGraphExample& ex : examples) pointers.push_back(&ex);
  const std::vector<std::vector<float>> probs = predict(net, pointers, batch_size);
  const int C = net.config.num_classes;
  MeshGraphEvalResult r;
  r.meshes = static_cast<int64_t>(examples.size());
  for (size_t m = 0; m < examples.size(); ++m) {
    const MeshGraphExample& ex = examples[m];
    GEOGRAD_CHECK(!ex.face_labels.empty(), ex.path, ": evaluation needs labels");
    const std::vector<int32_t> faces = face_predictions(probs[m], C, ex.faces);
    int64_t right = 0;
    for (size_t f = 0; f < faces.size(); ++f) right += faces[f] == ex.face_labels[f];
    int64_t labelled = 0, vertex_right = 0;
    for (int64_t v = 0; v < ex.num_vertices(); ++v) {
      if (ex.vertex_labels[v] < 0) continue;
      const float* p = &probs[m][v * C];
      ++labelled;
      vertex_right += std::max_element(p, p + C) - p == ex.vertex_labels[v];
    }
    FileScore s;
    s.path = ex.path;
    s.face_accuracy = s.accuracy = static_cast<double>(right) / std::max<size_t>(faces.size(), 1);
    r.face_accuracy += s.face_accuracy;
    r.vertex_accuracy += static_cast<double>(vertex_right) / std::max<int64_t>(labelled, 1);
    r.files.push_back(s);
  }
  if (r.meshes > 0) r.face_accuracy /= r.meshes, r.vertex_accuracy /= r.meshes;
  return r;
}

}  // namespace geograd::models::meshgraph
