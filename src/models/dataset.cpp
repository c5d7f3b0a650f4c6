// Dataset listings (layouts in geograd/models/dataset.h and models/pointcloud/data.h).
#include "geograd/models/dataset.h"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>

#include "geograd/core/error.h"
#include "geograd/io/labels.h"
#include "geograd/io/mesh_io.h"
#include "geograd/io/point_io.h"

namespace geograd::models {

namespace fs = std::filesystem;

namespace {

using Keep = std::function<bool(const fs::directory_entry&)>;

// The entries of `dir` (walked recursively with `recursive`) that `keep` accepts,
// sorted by path as a string.
std::vector<std::string> sorted_listing(const fs::path& dir, const Keep& keep, bool recursive = false) {
  std::vector<std::string> out;
  auto add = [&](const fs::directory_entry& e) {
    if (keep(e)) out.push_back(e.path().string());
  };
  if (recursive) {
    for (const auto& e : fs::recursive_directory_iterator(dir)) add(e);
  } else {
    for (const auto& e : fs::directory_iterator(dir)) add(e);
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::string> sorted_folders(const fs::path& dir) {
  return sorted_listing(dir, [](const fs::directory_entry& e) { return e.is_directory(); });
}

std::vector<std::string> sorted_files(const fs::path& dir, bool (*wanted)(const std::string&)) {
  return sorted_listing(dir, [wanted](const fs::directory_entry& e) {
    return e.is_regular_file() && wanted(e.path().string());
  });
}

[[noreturn]] void fail(const std::string& what, const std::string& message) { throw IoError(what + ": " + message); }

void require_dir(const fs::path& dir, const std::string& what) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) fail(dir.string(), "is not a directory (expected " + what + ")");
}

std::string seg_file(const std::string& root, const std::string& name) {
  return (fs::path(root) / "seg" / (name + ".eseg")).string();
}

// A class's files as samples labelled with the class last added to d.classes.
void add_class_files(Dataset& d, const std::vector<std::string>& files) {
  for (const std::string& f : files) {
    Sample s;
    s.path = f;
    s.name = fs::path(f).stem().string();
    s.label = static_cast<int32_t>(d.classes.size() - 1);
    d.samples.push_back(std::move(s));
  }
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

Dataset listed_split(const fs::path& root, const fs::path& prefix, const std::string& split) {
  Dataset d;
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
    Sample s;
    s.path = file.string();
    s.name = name;
    s.label = static_cast<int32_t>(it - d.classes.begin());
    d.samples.push_back(std::move(s));
  }
  return d;
}

}  // namespace

Dataset list_classification(const std::string& root, const std::string& split) {
  require_dir(root, "a MeshCNN classification dataset: <root>/<class>/<split>/*.obj");
  Dataset d;
  d.root = root;
  d.split = split;
  for (const std::string& class_dir : sorted_folders(root)) {
    d.classes.push_back(fs::path(class_dir).filename().string());
    const fs::path split_dir = fs::path(class_dir) / split;
    if (fs::is_directory(split_dir)) add_class_files(d, sorted_files(split_dir, io::is_mesh_file));
  }
  GEOGRAD_CHECK(!d.classes.empty(), root, ": no class folders (expected <root>/<class>/", split, "/*.obj)");
  return d;
}

Dataset list_segmentation(const std::string& root, const std::string& split, const std::string& sseg_dir) {
  require_dir(fs::path(root) / split, "a MeshCNN segmentation split: <root>/<split>/*.obj");
  Dataset d;
  d.root = root;
  d.split = split;
  for (const std::string& mesh : sorted_files(fs::path(root) / split, io::is_mesh_file)) {
    Sample s;
    s.path = mesh;
    s.name = fs::path(mesh).stem().string();
    s.seg_path = seg_file(root, s.name);
    if (!fs::is_regular_file(s.seg_path)) fail(s.path, "has no label file " + s.seg_path);
    if (!sseg_dir.empty()) {
      s.sseg_path = (fs::path(sseg_dir) / (s.name + ".seseg")).string();
      if (!fs::is_regular_file(s.sseg_path)) fail(s.path, "has no soft label file " + s.sseg_path);
    }
    d.samples.push_back(std::move(s));
  }

  std::set<int64_t> classes;
  const fs::path classes_txt = fs::path(root) / "classes.txt";
  if (fs::is_regular_file(classes_txt)) {
    for (int64_t c : io::read_label_values(classes_txt.string())) classes.insert(c);
  } else {
    for (const char* each : {"train", "test"}) {
      const fs::path dir = fs::path(root) / each;
      if (!fs::is_directory(dir)) continue;
      for (const std::string& mesh : sorted_files(dir, io::is_mesh_file)) {
        const std::string seg = seg_file(root, fs::path(mesh).stem().string());
        if (fs::is_regular_file(seg)) {
          for (int64_t c : io::read_label_values(seg)) classes.insert(c);
        }
      }
    }
  }
  GEOGRAD_CHECK(!classes.empty(), root, ": no segmentation classes found (classes.txt or seg/*.eseg)");
  d.label_offset = static_cast<int32_t>(*classes.begin());
  for (int64_t c : classes) d.classes.push_back(std::to_string(c));
  return d;
}

Dataset list_point_split(const std::string& root, const std::string& split, Task task) {
  GEOGRAD_CHECK(split == "train" || split == "test", "the split must be 'train' or 'test', got '", split, "'");
  GEOGRAD_CHECK_AS(IoError, fs::is_directory(root), root, ": no such directory");
  if (task == Task::Segmentation) return list_segmentation(root, split);
  const fs::path prefix = split_list_prefix(root);
  if (!prefix.empty()) return listed_split(root, prefix, split);
  const std::vector<std::string> class_dirs = sorted_folders(root);
  GEOGRAD_CHECK_AS(IoError, !class_dirs.empty(), root, ": no class folders (expected <root>/<class>/[", split,
                   "/]<files>)");
  bool has_splits = false;
  for (const fs::path c : class_dirs) has_splits |= fs::is_directory(c / "train") || fs::is_directory(c / "test");
  Dataset d;
  d.root = root;
  d.split = split;
  for (const fs::path c : class_dirs) {
    d.classes.push_back(c.filename().string());
    std::vector<std::string> files;
    if (has_splits) {
      if (fs::is_directory(c / split)) files = sorted_files(c / split, io::is_point_cloud_file);
    } else {
      const std::vector<std::string> all = sorted_files(c, io::is_point_cloud_file);
      for (size_t i = 0; i < all.size(); ++i)
        if ((i % 5 == 4) == (split == "test")) files.push_back(all[i]);
    }
    add_class_files(d, files);
  }
  return d;
}

std::string unpack_sseg(const std::string& root, const std::string& cache_dir) {
  const fs::path plain = fs::path(root) / "sseg";
  if (fs::is_directory(plain)) return plain.string();
  const fs::path archive = fs::path(root) / "sseg.tar.xz";
  if (!fs::is_regular_file(archive)) fail(root, "has neither sseg/ nor sseg.tar.xz");
  const fs::path name = fs::path(root).lexically_normal().filename().empty()
                            ? fs::path(root).lexically_normal().parent_path().filename()
                            : fs::path(root).lexically_normal().filename();
  const fs::path target = fs::path(cache_dir) / name;
  if (fs::is_regular_file(target / ".unpacked")) return (target / "sseg").string();

  // Unpack beside the target and rename, so a half-done extraction is never used.
  const fs::path tmp = fs::path(cache_dir) / (name.string() + ".tmp." + std::to_string(::getpid()));
  std::error_code ec;
  fs::remove_all(tmp, ec);
  fs::create_directories(tmp, ec);
  if (ec) fail(tmp.string(), "cannot be created: " + ec.message());
  auto quoted = [](const fs::path& p) {  // single-quoted for the shell
    std::string s = "'";
    for (char c : p.string()) s += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return s + "'";
  };
  const std::string cmd = "tar xJf " + quoted(archive) + " -C " + quoted(tmp);
  if (std::system(cmd.c_str()) != 0 || !fs::is_directory(tmp / "sseg")) {
    fs::remove_all(tmp, ec);
    fail(archive.string(), "could not be unpacked with `" + cmd + "` (are tar and xz installed?)");
  }
  std::ofstream(tmp / ".unpacked") << archive.string() << "\n";
  fs::rename(tmp, target, ec);
  if (ec) {  // another process finished first: use its copy
    fs::remove_all(tmp, ec);
    if (!fs::is_regular_file(target / ".unpacked")) fail(target.string(), "could not be created");
  }
  return (target / "sseg").string();
}

std::vector<std::string> collect_files(const std::vector<std::string>& inputs,
                                       const std::function<bool(const std::string&)>& wanted, const std::string& kinds) {
  std::vector<std::string> out;
  for (const std::string& in : inputs) {
    std::error_code ec;
    const fs::file_status status = fs::status(in, ec);
    if (!fs::exists(status) && !fs::is_symlink(fs::symlink_status(in, ec)))
      throw IoError(in + ": no such file or directory");
    if (!fs::is_directory(status)) {
      out.push_back(in);
      continue;
    }
    const std::vector<std::string> found = sorted_listing(
        in,
        [&](const fs::directory_entry& e) {
          // A link that cannot be followed (a loop, a missing target) is kept: its reader says what is wrong.
          std::error_code ec;
          return (e.is_regular_file(ec) || e.is_symlink(ec)) && wanted(e.path().string());
        },
        true);
    GEOGRAD_CHECK_AS(IoError, !found.empty(), in, ": no ", kinds, " in this directory");
    out.insert(out.end(), found.begin(), found.end());
  }
  return out;
}

}  // namespace geograd::models
