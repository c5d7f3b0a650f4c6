#include "geograd/models/pointcloud/data.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <filesystem>

#include "geograd/core/error.h"
#include "geograd/core/parallel.h"
#include "geograd/core/random.h"
#include "geograd/io/labels.h"
#include "geograd/io/mesh_io.h"
#include "geograd/io/point_io.h"
#include "geograd/mesh/edge_table.h"
#include "geograd/models/meshcnn/data.h"
#include "geograd/models/meshcnn/evaluate.h"
#include "geograd/models/pointcloud/augment.h"
#include "geograd/points/surface_sample.h"
#include "geograd/points/unit_sphere.h"

namespace geograd::models::pointcloud {

namespace fs = std::filesystem;

uint64_t file_seed(uint64_t seed, const std::string& name) {
  uint64_t h = 0xcbf29ce484222325ull;  // FNV-1a of the name: independent of listing order
  for (unsigned char c : name) h = (h ^ c) * 0x100000001b3ull;
  return hash_draw(seed ^ 0x9013a5ull, h);
}

namespace {

std::string number(double x) {
  std::ostringstream out;
  out << std::setprecision(3) << x;
  return out.str();
}

}  // namespace

std::vector<std::string> scale_warnings(const std::vector<float>& xyz, const std::string& path) {
  std::vector<std::string> w;
  const size_t n = xyz.size() / 3;
  double centre[3] = {0, 0, 0};
  float magnitude = 0;
  for (size_t i = 0; i < 3 * n; ++i) {
    if (!std::isfinite(xyz[i])) return w;  // refused by the normalisation, naming the point
    centre[i % 3] += xyz[i];
    magnitude = std::max(magnitude, std::abs(xyz[i]));
  }
  if (n == 0) return w;
  for (double& c : centre) c /= static_cast<double>(n);
  double radius = 0;  // what the normalisation divides by
  for (size_t i = 0; i < n; ++i) {
    double d2 = 0;
    for (int d = 0; d < 3; ++d) d2 += (xyz[3 * i + d] - centre[d]) * (xyz[3 * i + d] - centre[d]);
    radius = std::max(radius, std::sqrt(d2));
  }
  if (!(radius > 0)) return w;  // all points in one place: refused by the normalisation
  const std::string tail = ": the model has not seen such clouds, its answer may mean little";
  if (magnitude > kAbsurdCoordinate || magnitude < 1 / kAbsurdCoordinate)
    w.push_back(path + ": coordinates up to " + number(magnitude) + ", outside " + number(1 / kAbsurdCoordinate) +
                " .. " + number(kAbsurdCoordinate) + " (values of another type read as coordinates, or a wrong unit?)" +
                tail);
  // float32 resolves the coordinates to steps of `step`; scaled into the unit
  // sphere, a cloud spanning few such steps is rounding noise.
  const double step =
      static_cast<double>(std::nextafter(magnitude, std::numeric_limits<float>::infinity())) - magnitude;
  if (step > kCoincidentStep * radius)
    w.push_back(path + ": its points lie within " + number(radius) + " of their centre, at coordinates up to " +
                number(magnitude) + ": scaled into the unit sphere, they sit on a grid of " + number(step / radius) +
                " (float32 rounding), nearly coincident" + tail);
  // The bulk of the cloud: half of the points around its per-axis median (the
  // centroid would follow the outliers).
  std::vector<double> axis(n), dist(n, 0.0);
  for (int d = 0; d < 3; ++d) {
    for (size_t i = 0; i < n; ++i) axis[i] = xyz[3 * i + d];
    std::nth_element(axis.begin(), axis.begin() + n / 2, axis.end());
    const double median = axis[n / 2];
    for (size_t i = 0; i < n; ++i) dist[i] += (xyz[3 * i + d] - median) * (xyz[3 * i + d] - median);
  }
  std::nth_element(dist.begin(), dist.begin() + n / 2, dist.end());
  const double bulk = std::sqrt(dist[n / 2]);
  if (bulk < kConcentrated * radius)
    w.push_back(path + ": half of its points lie within " + number(bulk / radius) +
                " of its radius around their median (a few far points set the scale): scaled into the unit sphere, "
                "they shrink to a dot" + tail);
  return w;
}

namespace {

void check_sizes(const std::string& path, const CloudOptions& o) {
  GEOGRAD_CHECK(o.num_points >= 1, path, ": num_points must be positive");
  GEOGRAD_CHECK(o.num_points >= o.k, path, ": ", o.num_points, " points per cloud are fewer than k = ", o.k,
                " neighbours");
}

// Samples a triangle mesh; face_of receives each point's face, map (if given) the
// normalisation it applied.
PointExample sample_mesh(const std::string& path, const std::vector<double>& vertices,
                         const std::vector<int32_t>& faces, const CloudOptions& o, std::vector<int32_t>& face_of,
                         points::UnitSphereMap* map = nullptr) {
  PointExample ex;
  ex.path = path;
  ex.name = fs::path(path).stem().string();
  points::SurfaceSample s;
  try {
    s = points::sample_surface(vertices, faces, o.num_points, file_seed(o.seed, ex.name));
  } catch (const Error& e) {
    throw IoError(path + ": " + e.what());  // the sampler does not know the file
  }
  ex.xyz = std::move(s.points);
  ex.normals = std::move(s.normals);
  face_of = std::move(s.face);
  if (o.keep_original) ex.original_xyz = ex.xyz;
  ex.warnings = scale_warnings(ex.xyz, path);
  const points::UnitSphereMap m = points::fit_unit_sphere(ex.xyz, path);
  if (map) *map = m;
  return ex;
}

}  // namespace

PointExample load_cloud(const std::string& path, const CloudOptions& o) {
  return load_cloud(io::read_point_cloud(path), path, o);
}

PointExample load_cloud(const io::PointCloud& cloud, const std::string& path, const CloudOptions& o) {
  check_sizes(path, o);
  if (cloud.is_mesh()) {
    std::vector<int32_t> face_of;
    PointExample ex = sample_mesh(path, cloud.mesh.vertices, cloud.mesh.faces, o, face_of);
    ex.warnings.insert(ex.warnings.begin(), cloud.mesh.warnings.begin(), cloud.mesh.warnings.end());
    return ex;
  }
  io::validate_point_cloud(cloud.xyz, o.num_points, path);
  GEOGRAD_CHECK_AS(IoError, !o.need_normals || cloud.normals.defined(), path,
                   ": the model takes normals but the file has none");
  PointExample ex;
  ex.path = path;
  ex.name = fs::path(path).stem().string();
  const float* p = cloud.xyz.data<float>();
  ex.xyz.assign(p, p + 3 * static_cast<int64_t>(o.num_points));
  if (cloud.normals.defined()) {
    const float* q = cloud.normals.data<float>();
    ex.normals.assign(q, q + 3 * static_cast<int64_t>(o.num_points));
  }
  if (o.keep_original) ex.original_xyz = ex.xyz;
  ex.warnings = cloud.warnings;
  for (std::string& w : scale_warnings(ex.xyz, path)) ex.warnings.push_back(std::move(w));
  points::fit_unit_sphere(ex.xyz, path);
  return ex;
}

std::vector<int32_t> face_labels_from_edges(const std::string& source, const std::vector<double>& vertices,
                                            const std::vector<int32_t>& faces, const std::vector<int32_t>& edge_labels,
                                            std::vector<int32_t>& kept_faces) {
  kept_faces = mesh::remove_non_manifolds(vertices, faces).faces;
  const mesh::EdgeMesh em = mesh::build_edge_mesh(source, vertices, kept_faces);
  GEOGRAD_CHECK_AS(IoError, static_cast<int64_t>(edge_labels.size()) == em.num_edges(), source, ": ",
                   edge_labels.size(), " edge labels for ", em.num_edges(), " edges");
  return meshcnn::face_truth(edge_labels, meshcnn::face_edge_ids(em));
}

PointExample load_labelled_mesh(const std::string& mesh_path, const std::string& eseg_path, int32_t label_offset,
                                int64_t num_classes, const CloudOptions& o) {
  check_sizes(mesh_path, o);
  const io::TriangleSoup soup = io::read_mesh(mesh_path);
  const std::vector<int32_t> edge_labels = io::read_eseg(eseg_path, label_offset, num_classes);
  std::vector<int32_t> kept;
  std::vector<int32_t> face_label;
  try {
    face_label = face_labels_from_edges(mesh_path, soup.vertices, soup.faces, edge_labels, kept);
  } catch (const IoError& e) {
    throw IoError(std::string(e.what()) + " (labels from " + eseg_path + ")");
  }
  std::vector<int32_t> face_of;
  points::UnitSphereMap map;
  PointExample ex = sample_mesh(mesh_path, soup.vertices, kept, o, face_of, &map);
  ex.point_labels.resize(face_of.size());
  for (size_t i = 0; i < face_of.size(); ++i) ex.point_labels[i] = face_label[face_of[i]];
  const std::vector<double> centroids = face_centroids(soup.vertices, kept);
  ex.face_centroids.assign(centroids.begin(), centroids.end());
  map.apply(ex.face_centroids);
  ex.face_labels = std::move(face_label);
  return ex;
}

std::vector<PointExample> load_split(const Dataset& listing, Task task, const CloudOptions& options) {
  std::vector<PointExample> out(listing.samples.size());
  parallel_for_each(static_cast<int64_t>(out.size()), [&](int64_t i) {
    const Sample& s = listing.samples[i];
    out[i] = task == Task::Segmentation
                 ? load_labelled_mesh(s.path, s.seg_path, listing.label_offset, listing.num_classes(), options)
                 : load_cloud(s.path, options);
    out[i].label = s.label;
  });
  return out;
}

Batch make_batch(const std::vector<const PointExample*>& examples, const PointModelConfig& config,
                 const PointAugment* augment, uint64_t seed, int epoch, const std::vector<int64_t>& ids) {
  const int64_t B = static_cast<int64_t>(examples.size()), N = config.num_points;
  GEOGRAD_CHECK(B > 0, "make_batch: no examples");
  const bool normals = config.input_features == 3;
  GEOGRAD_CHECK(config.input_features == 0 || normals, "point models take 0 or 3 (normals) extra input features, not ",
                config.input_features);
  Batch batch;
  batch.input.xyz = Tensor::empty({B, N, 3});
  if (normals) batch.input.features = Tensor::empty({B, N, 3});
  const bool seg = config.task == Task::Segmentation;
  batch.targets = seg ? Tensor::empty({B, N}, DType::I32) : Tensor::empty({B}, DType::I32);
  for (const PointExample* ex : examples) {  // checked here: nothing may throw inside parallel_for
    GEOGRAD_CHECK(static_cast<int64_t>(ex->xyz.size()) == 3 * N, ex->path, ": ", ex->xyz.size() / 3,
                  " points, the model takes ", N);
    GEOGRAD_CHECK(!normals || ex->normals.size() == ex->xyz.size(), ex->path,
                  ": the model takes normals but the cloud has none");
    GEOGRAD_CHECK(!seg || ex->point_labels.empty() || static_cast<int64_t>(ex->point_labels.size()) == N, ex->path,
                  ": ", ex->point_labels.size(), " point labels for ", N, " points");
  }
  parallel_for(B, 1, [&](int64_t lo, int64_t hi) {
    for (int64_t b = lo; b < hi; ++b) {
      const PointExample& ex = *examples[b];
      float* xyz = batch.input.xyz.data<float>() + b * N * 3;
      float* nrm = normals ? batch.input.features.data<float>() + b * N * 3 : nullptr;
      int32_t* lab = seg ? batch.targets.data<int32_t>() + b * N : nullptr;
      std::copy(ex.xyz.begin(), ex.xyz.end(), xyz);
      if (nrm) std::copy(ex.normals.begin(), ex.normals.end(), nrm);
      if (lab && ex.point_labels.empty()) std::fill(lab, lab + N, -1);
      if (lab) std::copy(ex.point_labels.begin(), ex.point_labels.end(), lab);
      if (!seg) batch.targets.data<int32_t>()[b] = ex.label;
      if (augment) {
        const uint64_t id = ids.empty() ? static_cast<uint64_t>(b) : static_cast<uint64_t>(ids[b]);
        Rng rng(hash_draw(seed ^ 0xa06ull, (static_cast<uint64_t>(epoch) << 32) ^ id));
        augment_cloud(xyz, nrm, lab, N, *augment, rng);
      }
    }
  });
  return batch;
}

}  // namespace geograd::models::pointcloud
