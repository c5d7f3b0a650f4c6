#pragma once
// Which files make a dataset split, for every model family. Classes and files are
// sorted by name, so a listing is the same on every machine (the references walk
// directories in file-system order).
//   MeshCNN classification: <root>/<class>/<split>/*.obj; classes are the folder
//       names, sorted; a mesh's label is its class's index.
//   MeshCNN segmentation:   <root>/<split>/*.obj with <root>/seg/<name>.eseg (one
//       hard label per edge, in MeshCNN edge order) and <root>/sseg/<name>.seseg
//       (one row of per-class fractions per edge; io/labels.h). Labels are shifted
//       so the smallest class becomes 0: the classes are read from
//       <root>/classes.txt, or, when it is absent, collected from the .eseg files
//       of the train AND test meshes (the reference uses the current split only,
//       which can give the splits different offsets; it also writes classes.txt
//       into the dataset, which we never do).
//   Point models: the layouts of models/pointcloud/data.h (ModelNet's split lists,
//       or class folders with or without split folders, or MeshCNN segmentation).
// Mesh files are .obj, .off, .ply or .stl. In the shared data the sseg folders
// are packed as <root>/sseg.tar.xz: unpack_sseg extracts one with `tar xJf`
// into a cache directory (once; later calls reuse it) and returns the folder
// holding the .seseg files.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "geograd/models/task.h"

namespace geograd::models {

struct Sample {
  std::string path;        // the mesh or point-cloud file
  std::string name;        // file name without extension
  int32_t label = -1;      // classification: index into Dataset::classes
  std::string seg_path;    // segmentation: the .eseg file
  std::string sseg_path;   // segmentation: the .seseg file, if a soft-label folder was given
};

struct Dataset {
  std::string root;
  std::string split;                 // "train" or "test"
  std::vector<std::string> classes;  // class names (segmentation: the label values as written, "1".."8")
  int32_t label_offset = 0;          // segmentation: subtracted from .eseg values
  std::vector<Sample> samples;
  int64_t num_classes() const { return static_cast<int64_t>(classes.size()); }
};

Dataset list_classification(const std::string& root, const std::string& split);
// sseg_dir: folder of .seseg files ("" to skip soft labels; see unpack_sseg).
Dataset list_segmentation(const std::string& root, const std::string& split, const std::string& sseg_dir = "");
// A point model's split ("train" or "test") for the task.
Dataset list_point_split(const std::string& root, const std::string& split, Task task);

// <root>/sseg if it exists; else unpacks <root>/sseg.tar.xz under
// <cache_dir>/<root's folder name>/ (if not done before) and returns that sseg folder.
std::string unpack_sseg(const std::string& root, const std::string& cache_dir);

// The inputs as a list of files: files as given, directories walked recursively
// for the files `wanted` accepts (sorted within each directory). A missing input or
// a directory without such files is an IoError; `kinds` names them in the message
// (e.g. "mesh files (.obj .off .ply .stl)").
std::vector<std::string> collect_files(const std::vector<std::string>& inputs,
                                       const std::function<bool(const std::string&)>& wanted, const std::string& kinds);

}  // namespace geograd::models
