#pragma once
// Point-cloud datasets in memory. Every file becomes one cloud of num_points
// points, once (cached for the whole run), normalised to the unit sphere
// (centroid at the origin, farthest point at distance 1: PointNet++'s pc_normalize,
// whose radii assume it; points::fit_unit_sphere):
//   meshes (.obj .off .stl, .ply with faces): sampled on the surface, area-weighted,
//       with a seed fixed per file (hash of the run seed and the file name), so
//       every run with that seed sees the same points;
//   point clouds (.ply without faces, .xyz, .txt, .pts): the first num_points
//       points, as DGCNN and PointNet++ read theirs; fewer is an error.
// Layouts (classes and files sorted by name; listed by models/dataset.h):
//   classification  ModelNet's lists when the root has them:
//                   <prefix>_shape_names.txt (the classes in label order) and
//                   <prefix>_{train,test}.txt (one <class>_<id> per line, the file
//                   <root>/<class>/<class>_<id>.txt), as PointNet++ and DGCNN read
//                   modelnet40_normal_resampled; a listed file that is missing is an
//                   error. Else <root>/<class>/{train,test}/<file> (MeshCNN's layout),
//                   or <root>/<class>/<file> without split folders: then, per class in
//                   sorted order, every fifth file (positions 4, 9, ...) is test, the
//                   rest train.
//   segmentation    MeshCNN's: <root>/{train,test}/*.obj + <root>/seg/<name>.eseg.
//                   Protocol for carrying edge labels to points: a face's label is
//                   the majority of its three edges' .eseg labels (all three
//                   different: the smallest), exactly MeshCNN's face metric
//                   (models/meshcnn/evaluate.h face_truth) over the faces MeshCNN
//                   keeps (mesh::remove_non_manifolds); a sampled point takes the
//                   label of the face it was drawn on.
// Bad input is an error naming the file: unreadable file, empty cloud, NaN or
// infinite coordinates, all points identical, fewer points than num_points or k.
#include <cstdint>
#include <string>
#include <vector>

#include "geograd/io/point_io.h"
#include "geograd/models/dataset.h"
#include "geograd/models/pointcloud/config.h"
#include "geograd/models/pointcloud/network.h"
#include "geograd/models/pointcloud/presets.h"

namespace geograd::models::pointcloud {

struct PointExample {
  std::string name, path;
  int32_t label = -1;                 // classification: class index
  std::vector<float> xyz;             // N x 3, normalised
  std::vector<float> normals;         // N x 3 (surface or file normals), empty when the file has none
  std::vector<int32_t> point_labels;  // segmentation: N
  // Segmentation from a mesh: the centroids of its labelled faces (F x 3, in the
  // frame of xyz) and their labels, for per-face accuracy.
  std::vector<float> face_centroids;
  std::vector<int32_t> face_labels;
  std::vector<float> original_xyz;    // N x 3 before normalisation (only with CloudOptions::keep_original)
  // What reading the file repaired (polygons split into triangles), then scale_warnings'.
  std::vector<std::string> warnings;
};

// What load_cloud needs to know.
struct CloudOptions {
  int num_points = 1024;
  int k = 1;               // neighbours the model takes: num_points must be at least k
  uint64_t seed = 0;       // run seed; the per-file seed is derived from it and the file name
  bool need_normals = false;
  bool keep_original = false;  // also keep the points in the file's coordinates
};

// The per-file sampling seed.
uint64_t file_seed(uint64_t seed, const std::string& name);

// Clouds the unit-sphere normalisation cannot turn into anything like what a
// model trains on still get an answer; these warnings (each naming `path`) say
// how little it may mean. xyz: N x 3, the points the model sees, before
// normalisation. A warning for each of:
//   absurd coordinates  the largest |coordinate| above kAbsurdCoordinate or below
//                       its inverse: no unit shapes are measured in gives these
//                       (bytes of another type read as float, a wrong unit);
//   nearly coincident   float32's step at the cloud's coordinates above
//                       kCoincidentStep of its radius: in the unit sphere the points
//                       sit on a grid that coarse (a small object far from the
//                       origin: 1 m across at 10^5 m gives 0.016);
//   concentrated        half of the points within kConcentrated of the radius
//                       (the farthest point's distance from the centroid) around
//                       their per-axis median: a few outliers set the scale and
//                       the shape shrinks to a dot.
// Non-finite, empty or coincident clouds get none: they are refused (load_cloud).
inline constexpr double kAbsurdCoordinate = 1e10;
inline constexpr double kCoincidentStep = 1e-3;
inline constexpr double kConcentrated = 1e-2;
std::vector<std::string> scale_warnings(const std::vector<float>& xyz, const std::string& path);

// One file (mesh or point cloud) as a normalised cloud; errors name `path`;
// `warnings` holds what reading it repaired and then scale_warnings'.
PointExample load_cloud(const std::string& path, const CloudOptions& options);
// The same for a file already read (by io::read_point_cloud) from `path`.
PointExample load_cloud(const io::PointCloud& cloud, const std::string& path, const CloudOptions& options);
// A segmentation mesh and its .eseg file (labels minus offset, in [0, num_classes)).
PointExample load_labelled_mesh(const std::string& mesh_path, const std::string& eseg_path, int32_t label_offset,
                                int64_t num_classes, const CloudOptions& options);

// Per-face labels from MeshCNN edge labels (the protocol above), for meshes as
// the reader returns them: faces F x 3 in file order. Returns the kept faces'
// labels and fills `kept_faces` (F' x 3).
std::vector<int32_t> face_labels_from_edges(const std::string& source, const std::vector<double>& vertices,
                                            const std::vector<int32_t>& faces, const std::vector<int32_t>& edge_labels,
                                            std::vector<int32_t>& kept_faces);

// Triangle centroids, F x 3, of V x 3 vertices and F x 3 faces.
template <class T>
std::vector<T> face_centroids(const std::vector<T>& vertices, const std::vector<int32_t>& faces) {
  std::vector<T> out(faces.size());
  for (size_t f = 0; f < faces.size(); f += 3)
    for (size_t c = 0; c < 3; ++c)
      out[f + c] = (vertices[3 * faces[f] + c] + vertices[3 * faces[f + 1] + c] + vertices[3 * faces[f + 2] + c]) / 3;
  return out;
}

// Every sample of a listing, loaded once (in parallel; the first failing file's error is thrown).
std::vector<PointExample> load_split(const Dataset& listing, Task task, const CloudOptions& options);

// A batch: xyz (B, N, 3) and, with input_features = 3, the normals as features;
// augmented copies when `augment` is given (rng drawn per example from
// (seed, epoch, example index), so a batch does not depend on its neighbours).
// targets: (B) class ids (cls) or (B, N) point labels (seg), int32; -1 for a
// cloud without labels (inference).
struct Batch {
  PointBatch input;
  Tensor targets;
};
Batch make_batch(const std::vector<const PointExample*>& examples, const PointModelConfig& config,
                 const PointAugment* augment = nullptr, uint64_t seed = 0, int epoch = 0,
                 const std::vector<int64_t>& example_ids = {});

}  // namespace geograd::models::pointcloud
