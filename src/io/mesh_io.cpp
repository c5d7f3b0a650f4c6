// Mesh reading entry points: format dispatch, the checks common to every
// format, and the polygon -> triangle step.
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>

#include "mesh_io_detail.h"

namespace geograd::io {

namespace detail {

std::string read_file_bytes(const std::string& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) fail(path, "no such file");
  if (std::filesystem::is_directory(status)) fail(path, "is a directory, not a file");
  if (!std::filesystem::is_regular_file(status)) {
    fail(path, "is not a regular file (a FIFO, socket or device cannot be read as a whole)");
  }
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) fail(path, "cannot be opened for reading");
  const std::streamoff size = in.tellg();
  if (size <= 0) fail(path, "is empty");
  std::string bytes(static_cast<size_t>(size), '\0');
  in.seekg(0);
  if (!in.read(bytes.data(), size)) fail(path, "read error after ", in.gcount(), " of ", size, " bytes");
  return bytes;
}

}  // namespace detail

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

namespace {

// Holds for every parser's output; the parsers report the precise location of a
// violation themselves, this is the net under them.
void check_soup(const PolygonSoup& s) {
  using detail::fail;
  if (s.num_faces() <= 0) fail(s.source, "has no faces");
  const int64_t nv = s.num_vertices();
  for (int64_t f = 0; f < s.num_faces(); ++f) {
    if (s.corners(f) < 3) fail(s.source, "face ", f, " has ", s.corners(f), " corners (a face needs at least 3)");
  }
  for (int32_t i : s.face_indices) {
    if (i < 0 || i >= nv) fail(s.source, "vertex index ", i, " is out of range (", nv, " vertices)");
  }
  for (int64_t v = 0; v < nv; ++v) {
    if (!detail::finite3(&s.vertices[3 * v])) fail(s.source, "vertex ", v, " has a NaN or infinite coordinate");
  }
}

}  // namespace

bool is_mesh_file(const std::string& path) {
  const std::string ext = lower_extension(path);
  return ext == ".obj" || ext == ".off" || ext == ".ply" || ext == ".stl";
}

PolygonSoup parse_polygons(std::string_view bytes, const std::string& name) {
  const std::string ext = lower_extension(name);
  PolygonSoup soup;
  if (ext == ".obj") soup = detail::parse_obj(bytes, name);
  else if (ext == ".off") soup = detail::parse_off(bytes, name);
  else if (ext == ".ply") soup = detail::parse_ply(bytes, name);
  else if (ext == ".stl") soup = detail::parse_stl(bytes, name);
  else detail::fail(name, "unknown mesh format '", ext, "' (expected .obj, .off, .ply or .stl)");
  soup.source = name;
  check_soup(soup);
  return soup;
}

PolygonSoup read_polygons(const std::string& path) { return parse_polygons(detail::read_file_bytes(path), path); }

TriangleSoup triangulate(PolygonSoup soup, PolygonPolicy policy) {
  TriangleSoup out;
  out.source = std::move(soup.source);
  out.vertices = std::move(soup.vertices);
  int64_t polygons = 0;
  out.faces.reserve(3 * static_cast<size_t>(soup.num_faces()));
  for (int64_t f = 0; f < soup.num_faces(); ++f) {
    const int32_t* c = soup.face_indices.data() + soup.face_offsets[f];
    const int64_t k = soup.corners(f);
    if (k > 3) {
      if (policy == PolygonPolicy::Reject) {
        detail::fail(out.source, "face ", f, " has ", k,
                     " corners; MeshCNN needs triangles (triangulate the mesh first, or read it with "
                     "PolygonPolicy::FanTriangulate)");
      }
      ++polygons;
    }
    for (int64_t i = 1; i + 1 < k; ++i) out.faces.insert(out.faces.end(), {c[0], c[i], c[i + 1]});
  }
  if (polygons > 0) {
    out.warnings.push_back(::geograd::detail::concat(out.source, ": ", polygons,
                                          " faces with more than 3 corners were split into triangles (fan from "
                                          "their first corner)"));
  }
  return out;
}

TriangleSoup read_mesh(const std::string& path, const MeshReadOptions& options) {
  return triangulate(read_polygons(path), options.polygons);
}

}  // namespace geograd::io
