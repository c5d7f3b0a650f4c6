// MeshCNN dataset listing and label files (layouts in geograd/mesh/dataset.h).
#include "geograd/mesh/dataset.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>

#include "../io/mesh_io_detail.h"
#include "geograd/core/error.h"
#include "geograd/io/mesh_io.h"

namespace geograd::mesh {

namespace fs = std::filesystem;
using io::detail::fail;

namespace {

void require_dir(const fs::path& dir, const char* what) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) fail(dir.string(), "is not a directory (expected ", what, ")");
}

std::vector<fs::path> sorted_entries(const fs::path& dir, bool directories) {
  std::vector<fs::path> out;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (directories ? entry.is_directory() : (entry.is_regular_file() && io::is_mesh_file(entry.path().string()))) {
      out.push_back(entry.path());
    }
  }
  std::sort(out.begin(), out.end(), [](const fs::path& a, const fs::path& b) { return a.filename() < b.filename(); });
  return out;
}

// Whole-number values of a text file, one or more per line.
std::vector<int64_t> read_integers(const std::string& path) {
  const std::string bytes = io::detail::read_file_bytes(path);
  io::detail::LineReader lines(bytes);
  std::string_view line, tok;
  std::vector<int64_t> out;
  while (lines.next(line)) {
    while (io::detail::next_token(line, tok)) {
      double v = 0;
      if (!io::detail::parse_double(tok, v) || v != std::floor(v) || std::fabs(v) > 2e9) {
        fail(path, "line ", lines.number(), ": '", tok, "' is not a whole-number label");
      }
      out.push_back(static_cast<int64_t>(v));
    }
  }
  return out;
}

std::string seg_file(const std::string& root, const std::string& name) {
  return (fs::path(root) / "seg" / (name + ".eseg")).string();
}

}  // namespace

MeshDataset list_classification(const std::string& root, const std::string& split) {
  require_dir(root, "a MeshCNN classification dataset: <root>/<class>/<split>/*.obj");
  MeshDataset d;
  d.root = root;
  d.split = split;
  for (const fs::path& class_dir : sorted_entries(root, true)) {
    d.classes.push_back(class_dir.filename().string());
    const fs::path split_dir = class_dir / split;
    if (!fs::is_directory(split_dir)) continue;
    for (const fs::path& mesh : sorted_entries(split_dir, false)) {
      MeshSample s;
      s.mesh_path = mesh.string();
      s.name = mesh.stem().string();
      s.label = static_cast<int32_t>(d.classes.size() - 1);
      d.samples.push_back(std::move(s));
    }
  }
  GEOGRAD_CHECK(!d.classes.empty(), root, ": no class folders (expected <root>/<class>/", split, "/*.obj)");
  return d;
}

MeshDataset list_segmentation(const std::string& root, const std::string& split, const std::string& sseg_dir) {
  require_dir(fs::path(root) / split, "a MeshCNN segmentation split: <root>/<split>/*.obj");
  MeshDataset d;
  d.root = root;
  d.split = split;
  for (const fs::path& mesh : sorted_entries(fs::path(root) / split, false)) {
    MeshSample s;
    s.mesh_path = mesh.string();
    s.name = mesh.stem().string();
    s.seg_path = seg_file(root, s.name);
    if (!fs::is_regular_file(s.seg_path)) fail(s.mesh_path, "has no label file ", s.seg_path);
    if (!sseg_dir.empty()) {
      s.sseg_path = (fs::path(sseg_dir) / (s.name + ".seseg")).string();
      if (!fs::is_regular_file(s.sseg_path)) fail(s.mesh_path, "has no soft label file ", s.sseg_path);
    }
    d.samples.push_back(std::move(s));
  }

  std::set<int64_t> classes;
  const fs::path classes_txt = fs::path(root) / "classes.txt";
  if (fs::is_regular_file(classes_txt)) {
    for (int64_t c : read_integers(classes_txt.string())) classes.insert(c);
  } else {
    for (const char* each : {"train", "test"}) {
      const fs::path dir = fs::path(root) / each;
      if (!fs::is_directory(dir)) continue;
      for (const fs::path& mesh : sorted_entries(dir, false)) {
        const std::string seg = seg_file(root, mesh.stem().string());
        if (fs::is_regular_file(seg)) {
          for (int64_t c : read_integers(seg)) classes.insert(c);
        }
      }
    }
  }
  GEOGRAD_CHECK(!classes.empty(), root, ": no segmentation classes found (classes.txt or seg/*.eseg)");
  d.label_offset = static_cast<int32_t>(*classes.begin());
  for (int64_t c : classes) d.classes.push_back(std::to_string(c));
  return d;
}

std::vector<int32_t> read_eseg(const std::string& path, int32_t offset, int64_t num_classes) {
  std::vector<int32_t> out;
  for (int64_t v : read_integers(path)) {
    const int64_t label = v - offset;
    if (label < 0 || label >= num_classes) {
      fail(path, "edge ", out.size(), ": label ", v, " is outside the ", num_classes, " classes starting at ", offset);
    }
    out.push_back(static_cast<int32_t>(label));
  }
  return out;
}

std::vector<float> read_seseg(const std::string& path, int64_t& columns) {
  const std::string bytes = io::detail::read_file_bytes(path);
  io::detail::LineReader lines(bytes);
  std::string_view line, tok;
  std::vector<float> out;
  columns = -1;
  while (lines.next(line)) {
    int64_t n = 0;
    while (io::detail::next_token(line, tok)) {
      double v = 0;
      if (!io::detail::parse_double(tok, v) || !std::isfinite(v)) {
        fail(path, "line ", lines.number(), ": '", tok, "' is not a number");
      }
      out.push_back(static_cast<float>(v));
      ++n;
    }
    if (n == 0) continue;
    if (columns < 0) columns = n;
    if (n != columns) fail(path, "line ", lines.number(), ": ", n, " values, earlier lines have ", columns);
  }
  if (columns < 0) fail(path, "has no labels");
  return out;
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
  if (ec) fail(tmp.string(), "cannot be created: ", ec.message());
  auto quoted = [](const fs::path& p) {  // single-quoted for the shell
    std::string s = "'";
    for (char c : p.string()) s += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return s + "'";
  };
  const std::string cmd = "tar xJf " + quoted(archive) + " -C " + quoted(tmp);
  if (std::system(cmd.c_str()) != 0 || !fs::is_directory(tmp / "sseg")) {
    fs::remove_all(tmp, ec);
    fail(archive.string(), "could not be unpacked with `", cmd, "` (are tar and xz installed?)");
  }
  std::ofstream(tmp / ".unpacked") << archive.string() << "\n";
  fs::rename(tmp, target, ec);
  if (ec) {  // another process finished first: use its copy
    fs::remove_all(tmp, ec);
    if (!fs::is_regular_file(target / ".unpacked")) fail(target.string(), "could not be created");
  }
  return (target / "sseg").string();
}

}  // namespace geograd::mesh
