#include "geograd/models/meshgraph/data.h"

#include <cmath>
#include <filesystem>

#include "geograd/core/error.h"
#include "geograd/core/parallel.h"
#include "geograd/io/labels.h"
#include "geograd/mesh/meshcnn_prepare.h"
#include "geograd/models/meshcnn/data.h"
#include "geograd/models/meshcnn/evaluate.h"
#include "geograd/models/pointcloud/augment.h"
#include "geograd/points/unit_sphere.h"

namespace geograd::models::meshgraph {

std::vector<int32_t> vertex_labels_from_edges(int64_t V, const std::vector<int32_t>& edges,
                                              const std::vector<int32_t>& edge_labels, int C) {
  GEOGRAD_CHECK(edges.size() == 2 * edge_labels.size(), edge_labels.size(), " edge labels for ", edges.size() / 2,
                " edges");
  std::vector<int32_t> votes(static_cast<size_t>(V) * C, 0);
  for (size_t e = 0; e < edge_labels.size(); ++e)
    for (int k = 0; k < 2; ++k) ++votes[static_cast<size_t>(edges[2 * e + k]) * C + edge_labels[e]];
  std::vector<int32_t> out(V, -1);
  for (int64_t v = 0; v < V; ++v) {
    int32_t best = 0;
    for (int32_t c = 0; c < C; ++c) best = votes[v * C + c] > best ? votes[v * C + c] : best;
    if (best == 0) continue;
    for (int32_t c = 0; c < C && out[v] < 0; ++c)
      if (votes[v * C + c] == best) out[v] = c;
  }
  return out;
}

std::vector<float> vertex_normals(const std::vector<double>& p, const std::vector<int32_t>& faces) {
  std::vector<double> n(p.size(), 0.0);
  for (size_t f = 0; f < faces.size(); f += 3) {
    const double* a = &p[3 * faces[f]];
    const double* b = &p[3 * faces[f + 1]];
    const double* c = &p[3 * faces[f + 2]];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    // The cross product's length is twice the area: summing it weights by area.
    const double cross[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
    for (int k = 0; k < 3; ++k)
      for (int d = 0; d < 3; ++d) n[3 * faces[f + k] + d] += cross[d];
  }
  std::vector<float> out(p.size(), 0.0f);
  for (size_t v = 0; v < p.size(); v += 3) {
    const double len = std::sqrt(n[v] * n[v] + n[v + 1] * n[v + 1] + n[v + 2] * n[v + 2]);
    if (len > 0)
      for (int d = 0; d < 3; ++d) out[v + d] = static_cast<float>(n[v + d] / len);
  }
  return out;
}

namespace {

// The example without labels, and the edge table its labels are read against.
MeshGraphExample from_prepared(const std::string& path, mesh::PreparedMesh prepared, const MeshGraphConfig& config) {
  MeshGraphExample ex;
  ex.path = path;
  ex.name = std::filesystem::path(path).stem().string();
  const mesh::EdgeMesh& m = prepared.mesh;
  ex.vertices = m.vertices;
  ex.faces = m.faces;
  ex.xyz.assign(m.vertices.begin(), m.vertices.end());
  points::fit_unit_sphere(ex.xyz, path);
  ex.normals = vertex_normals(m.vertices, m.faces);
  ex.op = block_operator(config, graph::mesh_vertex_graph(m.num_vertices(), m.faces));
  ex.warnings = std::move(prepared.warnings);
  return ex;
}

}  // namespace

MeshGraphExample load_mesh_graph(const std::string& path, const MeshGraphConfig& config) {
  return from_prepared(path, mesh::prepare_mesh(path), config);
}

MeshGraphExample load_labelled_mesh_graph(const Sample& s, const Dataset& listing, const MeshGraphConfig& config) {
  mesh::PreparedMesh prepared = mesh::prepare_mesh(s.path);
  const std::vector<int32_t> edge_labels = io::read_eseg(s.seg_path, listing.label_offset, listing.num_classes());
  GEOGRAD_CHECK_AS(IoError, static_cast<int64_t>(edge_labels.size()) == prepared.mesh.num_edges(), s.seg_path, ": ",
                   edge_labels.size(), " edge labels for the ", prepared.mesh.num_edges(), " edges of ", s.path);
  const std::vector<int32_t> face_edges = meshcnn::face_edge_ids(prepared.mesh);
  std::vector<int32_t> vertex_labels = vertex_labels_from_edges(
      prepared.mesh.num_vertices(), prepared.mesh.edges, edge_labels, static_cast<int>(listing.num_classes()));
  MeshGraphExample ex = from_prepared(s.path, std::move(prepared), config);
  ex.vertex_labels = std::move(vertex_labels);
  ex.face_labels = meshcnn::face_truth(edge_labels, face_edges);
  return ex;
}

std::vector<MeshGraphExample> load_graph_split(const Dataset& listing, const MeshGraphConfig& config) {
  std::vector<MeshGraphExample> out(listing.samples.size());
  parallel_for_each(static_cast<int64_t>(out.size()),
                    [&](int64_t i) { out[i] = load_labelled_mesh_graph(listing.samples[i], listing, config); });
  return out;
}

GraphBatch make_graph_batch(const std::vector<const MeshGraphExample*>& examples, pointcloud::Rotation rotate,
                            uint64_t seed, int epoch, const std::vector<int64_t>& ids) {
  GEOGRAD_CHECK(!examples.empty(), "make_graph_batch: no examples");
  std::vector<graph::CsrGraph> ops;
  bool labelled = true;
  for (const MeshGraphExample* ex : examples) {
    ops.push_back(ex->op);
    labelled = labelled && !ex->vertex_labels.empty();
  }
  graph::GraphBatch g = graph::batch(ops);
  const int64_t N = g.graph.num_nodes(), B = static_cast<int64_t>(examples.size());
  GraphBatch out;
  out.input.features = Tensor::empty({N, 6});
  if (labelled) out.targets = Tensor::empty({N}, DType::I32);
  pointcloud::PointAugment augment;
  augment.rotation = rotate;
  parallel_for(B, 1, [&](int64_t lo, int64_t hi) {
    for (int64_t b = lo; b < hi; ++b) {
      const MeshGraphExample& ex = *examples[b];
      const int64_t V = ex.num_vertices(), first = g.node_offsets[b];
      std::vector<float> xyz = ex.xyz, normals = ex.normals;
      if (rotate != pointcloud::Rotation::None) {
        const uint64_t id = ids.empty() ? static_cast<uint64_t>(b) : static_cast<uint64_t>(ids[b]);
        Rng rng(hash_draw(seed ^ 0x96a9ull, (static_cast<uint64_t>(epoch) << 32) ^ id));
        pointcloud::augment_cloud(xyz.data(), normals.data(), nullptr, V, augment, rng);
      }
      float* f = out.input.features.data<float>() + first * 6;
      for (int64_t v = 0; v < V; ++v)
        for (int d = 0; d < 3; ++d) f[6 * v + d] = xyz[3 * v + d], f[6 * v + 3 + d] = normals[3 * v + d];
      if (labelled) std::copy(ex.vertex_labels.begin(), ex.vertex_labels.end(), out.targets.data<int32_t>() + first);
    }
  });
  out.input.op = std::move(g.graph);
  out.input.graph_id = std::move(g.graph_id);
  out.input.num_graphs = B;
  return out;
}

}  // namespace geograd::models::meshgraph
