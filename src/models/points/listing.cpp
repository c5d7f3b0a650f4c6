// Which files make the train and test splits of a point-model dataset
// (the layouts are described in models/points/data.h).
#include <algorithm>
#include <filesystem>
#include <fstream>

#include "geograd/core/error.h"
#include "geograd/models/points/data.h"

namespace geograd::models::points {

namespace fs = std::filesystem;

namespace {

std::vector<fs::path> sorted(const fs::path& dir, bool directories) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (directories ? e.is_directory() : (e.is_regular_file() && io::is_point_cloud_file(e.path().string())))
      out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

// The non-blank lines of a list file, trimmed (the lists ship with CRLF endings too).
std::vector<std::string> list_lines(const fs::path& path) {
  std::ifstream in(path);
  GEOGRAD_CHECK_AS(IoError, in.good(), path.string(), ": cannot open");
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    const size_t b = line.find_first_not_of(" \t\r"), e = line.find_last_not_of(" \t\r");
    if (b != std::string::npos) lines.push_back(line.substr(b, e - b + 1));
  }
  return lines;
}

// ModelNet's own split, as PointNet++'s loaders read it: <prefix>_shape_names.txt
// holds the classes in label order, <prefix>_{train,test}.txt one shape name
// <class>_<id> per line, stored as <root>/<class>/<name>.txt. Returns the prefix
// path (<root>/modelnet40_), or empty when the root has no such lists; two sets
// (say modelnet10_ and modelnet40_) are an error, as the choice would be a guess.
fs::path split_list_prefix(const fs::path& root) {
  std::vector<fs::path> found;
  for (const auto& e : fs::directory_iterator(root)) {
    const std::string name = e.path().filename().string();
    const std::string tail = "_shape_names.txt";
    if (!e.is_regular_file() || name.size() <= tail.size() || name.compare(name.size() - tail.size(), tail.size(), tail))
      continue;
    const fs::path prefix = root / name.substr(0, name.size() - tail.size() + 1);
    if (fs::is_regular_file(prefix.string() + "train.txt") && fs::is_regular_file(prefix.string() + "test.txt"))
      found.push_back(prefix);
  }
  std::sort(found.begin(), found.end());
  GEOGRAD_CHECK_AS(IoError, found.size() <= 1, root.string(), ": ", found.size(), " sets of split lists (",
                   found[0].filename().string(), "*, ", found[1].filename().string(), "*); keep one");
  return found.empty() ? fs::path() : found[0];
}

mesh::MeshDataset listed_split(const fs::path& root, const fs::path& prefix, const std::string& split) {
  mesh::MeshDataset d;
  d.root = root.string();
  d.split = split;
  d.classes = list_lines(prefix.string() + "shape_names.txt");
  GEOGRAD_CHECK_AS(IoError, !d.classes.empty(), prefix.string(), "shape_names.txt: no class names");
  const fs::path list = prefix.string() + split + ".txt";
  const std::vector<std::string> names = list_lines(list);
  for (size_t line = 0; line < names.size(); ++line) {
    const std::string& name = names[line];
    const size_t cut = name.rfind('_');
    const std::string cls = cut == std::string::npos ? "" : name.substr(0, cut);
    const auto it = std::find(d.classes.begin(), d.classes.end(), cls);
    GEOGRAD_CHECK_AS(IoError, it != d.classes.end(), list.string(), " line ", line + 1, ": '", name,
                     "' is not <class>_<id> for a class of shape_names.txt");
    const fs::path file = root / cls / (name + ".txt");
    GEOGRAD_CHECK_AS(IoError, fs::is_regular_file(file), list.string(), " line ", line + 1, " names '", name, "' but ",
                     file.string(), " is missing (the lists define the split; without them every fifth file of a "
                     "class is test)");
    mesh::MeshSample s;
    s.mesh_path = file.string();
    s.name = name;
    s.label = static_cast<int32_t>(it - d.classes.begin());
    d.samples.push_back(std::move(s));
  }
  return d;
}

}  // namespace

mesh::MeshDataset list_point_split(const std::string& root, const std::string& split, const std::string& task) {
  GEOGRAD_CHECK(split == "train" || split == "test", "the split must be 'train' or 'test', got '", split, "'");
  GEOGRAD_CHECK_AS(IoError, fs::is_directory(root), root, ": no such directory");
  if (task == "seg") return mesh::list_segmentation(root, split);
  GEOGRAD_CHECK(task == "cls", "unknown task '", task, "' (cls or seg)");
  const fs::path prefix = split_list_prefix(root);
  if (!prefix.empty()) return listed_split(root, prefix, split);
  const std::vector<fs::path> class_dirs = sorted(root, true);
  GEOGRAD_CHECK_AS(IoError, !class_dirs.empty(), root, ": no class folders (expected <root>/<class>/[", split,
                   "/]<files>)");
  bool has_splits = false;
  for (const fs::path& c : class_dirs) has_splits |= fs::is_directory(c / "train") || fs::is_directory(c / "test");
  mesh::MeshDataset d;
  d.root = root;
  d.split = split;
  for (const fs::path& c : class_dirs) {
    d.classes.push_back(c.filename().string());
    std::vector<fs::path> files;
    if (has_splits) {
      if (fs::is_directory(c / split)) files = sorted(c / split, false);
    } else {
      const std::vector<fs::path> all = sorted(c, false);
      for (size_t i = 0; i < all.size(); ++i)
        if ((i % 5 == 4) == (split == "test")) files.push_back(all[i]);
    }
    for (const fs::path& f : files) {
      mesh::MeshSample s;
      s.mesh_path = f.string();
      s.name = f.stem().string();
      s.label = static_cast<int32_t>(d.classes.size() - 1);
      d.samples.push_back(std::move(s));
    }
  }
  return d;
}

}  // namespace geograd::models::points
