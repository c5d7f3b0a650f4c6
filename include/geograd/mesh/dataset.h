#pragma once
// MeshCNN dataset layouts and label files. Everything is sorted by name, so a
// listing is the same on every machine (the reference walks directories in
// file-system order).
//   classification: <root>/<class>/<split>/*.obj; classes are the folder names,
//       sorted; a mesh's label is its class's index.
//   segmentation:   <root>/<split>/*.obj with <root>/seg/<name>.eseg (one hard
//       label per edge, in MeshCNN edge order) and <root>/sseg/<name>.seseg
//       (one row of per-class fractions per edge). Labels are shifted so the
//       smallest class becomes 0: the classes are read from <root>/classes.txt,
//       or, when it is absent, collected from the .eseg files of the train AND
//       test meshes (the reference uses the current split only, which can give
//       the splits different offsets; it also writes classes.txt into the
//       dataset, which we never do).
// Mesh files are .obj, .off, .ply or .stl. In the shared data the sseg folders
// are packed as <root>/sseg.tar.xz: unpack_sseg extracts one with `tar xJf`
// into a cache directory (once; later calls reuse it) and returns the folder
// holding the .seseg files.
#include <cstdint>
#include <string>
#include <vector>

namespace geograd::mesh {

struct MeshSample {
  std::string mesh_path;
  std::string name;        // file name without extension
  int32_t label = -1;      // classification: index into MeshDataset::classes
  std::string seg_path;    // segmentation: the .eseg file
  std::string sseg_path;   // segmentation: the .seseg file, if a soft-label folder was given
};

struct MeshDataset {
  std::string root;
  std::string split;                 // "train" or "test"
  std::vector<std::string> classes;  // class names (segmentation: the label values as written, "1".."8")
  int32_t label_offset = 0;          // segmentation: subtracted from .eseg values
  std::vector<MeshSample> samples;
  int64_t num_classes() const { return static_cast<int64_t>(classes.size()); }
};

MeshDataset list_classification(const std::string& root, const std::string& split);
// sseg_dir: folder of .seseg files ("" to skip soft labels; see unpack_sseg).
MeshDataset list_segmentation(const std::string& root, const std::string& split, const std::string& sseg_dir = "");

// Hard labels, one per line, minus `offset`; each must land in [0, num_classes).
std::vector<int32_t> read_eseg(const std::string& path, int32_t offset, int64_t num_classes);
// Soft labels as stored: E rows of `columns` fractions (E x columns, row-major).
// The reference binarises them (> 0) when it loads them.
std::vector<float> read_seseg(const std::string& path, int64_t& columns);

// <root>/sseg if it exists; else unpacks <root>/sseg.tar.xz under
// <cache_dir>/<root's folder name>/ (if not done before) and returns that sseg folder.
std::string unpack_sseg(const std::string& root, const std::string& cache_dir);

}  // namespace geograd::mesh
