#include "geograd/models/diffusionnet/data.h"

#include <filesystem>

#include "geograd/core/error.h"
#include "geograd/core/parallel.h"
#include "geograd/io/labels.h"
#include "geograd/models/pointcloud/augment.h"
#include "geograd/models/pointcloud/data.h"
#include "geograd/spectral/features.h"
#include "geograd/spectral/heat_kernel.h"

namespace fs = std::filesystem;

namespace geograd::models::diffusionnet {

namespace {

Tensor float_tensor(const double* values, const Shape& shape) {
  return Tensor::from_vector(std::vector<double>(values, values + shape.numel()), shape).to(DType::F32);
}

// Normalises `mesh` and fills the example's geometry, operators and inputs.
MeshExample prepare(io::TriangleSoup mesh, const std::string& path, const LoadOptions& o) {
  MeshExample ex;
  ex.path = path;
  ex.name = fs::path(path).stem().string();
  ex.warnings = mesh.warnings;
  mesh = spectral::unit_radius(std::move(mesh));
  spectral::OperatorOptions op_options;
  op_options.eigenpairs = o.config.eigenpairs;
  const spectral::CachedOperators cached = spectral::cached_operators(mesh, op_options, o.cache_dir);
  ex.cached = cached.hit;
  ex.operators = spectral::operator_tensors(cached.operators, DType::F32);
  const int64_t V = mesh.num_vertices();
  ex.xyz = float_tensor(mesh.vertices.data(), Shape{V, 3});
  if (o.config.input == Input::Hks) {
    const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> hks =
        spectral::heat_kernel_signatures(cached.operators.basis, spectral::hks_times(o.config.hks_times));
    ex.hks = float_tensor(hks.data(), Shape{V, o.config.hks_times});
  }
  ex.face_index = Tensor::from_vector(mesh.faces, Shape{static_cast<int64_t>(mesh.faces.size())});
  ex.vertices = std::move(mesh.vertices);
  ex.faces = std::move(mesh.faces);
  return ex;
}

}  // namespace

std::string default_cache_dir() { return (fs::temp_directory_path() / "geograd-diffusionnet-operators").string(); }

MeshExample load_mesh(const std::string& path, const LoadOptions& options) {
  return prepare(io::read_mesh(path), path, options);
}

MeshExample load_labelled_mesh(const std::string& path, const std::string& eseg_path, int32_t label_offset,
                               int64_t num_classes, const LoadOptions& options) {
  io::TriangleSoup mesh = io::read_mesh(path);
  const std::vector<int32_t> edge_labels = io::read_eseg(eseg_path, label_offset, num_classes);
  std::vector<int32_t> kept;
  std::vector<int32_t> face_labels;
  try {
    face_labels = pointcloud::face_labels_from_edges(path, mesh.vertices, mesh.faces, edge_labels, kept);
  } catch (const IoError& e) {
    throw IoError(std::string(e.what()) + " (labels from " + eseg_path + ")");
  }
  if (kept.size() != mesh.faces.size())
    mesh.warnings.push_back(path + ": dropped " + std::to_string((mesh.faces.size() - kept.size()) / 3) +
                            " zero-area or non-manifold faces (as MeshCNN, whose edge labels these are)");
  mesh.faces = std::move(kept);
  MeshExample ex = prepare(std::move(mesh), path, options);
  ex.face_labels = std::move(face_labels);
  return ex;
}

Dataset list_split(const ModelConfig& config, const std::string& root, const std::string& split) {
  return config.task == Task::Segmentation ? list_segmentation(root, split) : list_classification(root, split);
}

std::vector<MeshExample> load_split(const Dataset& listing, const LoadOptions& options) {
  std::vector<MeshExample> out(listing.samples.size());
  const bool seg = options.config.task == Task::Segmentation;
  parallel_for_each(static_cast<int64_t>(out.size()), [&](int64_t i) {
    const Sample& s = listing.samples[i];
    out[i] = seg ? load_labelled_mesh(s.path, s.seg_path, listing.label_offset, listing.num_classes(), options)
                 : load_mesh(s.path, options);
    out[i].label = s.label;
  });
  return out;
}

Tensor input_features(const MeshExample& ex, const ModelConfig& config, Rng* rotate) {
  if (config.input == Input::Hks) return ex.hks;
  if (!rotate) return ex.xyz;
  Tensor xyz = ex.xyz.clone();
  pointcloud::PointAugment so3;
  so3.rotation = pointcloud::Rotation::So3;
  pointcloud::augment_cloud(xyz.data<float>(), nullptr, nullptr, xyz.size(0), so3, *rotate);
  return xyz;
}

}  // namespace geograd::models::diffusionnet
