// Point-cloud reading: format dispatch, PLY through the mesh reader's parser,
// meshes through read_mesh, and the loaders' input check.
#include "geograd/io/point_io.h"

#include <algorithm>
#include <cmath>

#include "mesh_io_detail.h"
#include "point_io_detail.h"

namespace geograd::io {

namespace {

bool is_text_cloud(const std::string& ext) { return ext == ".xyz" || ext == ".txt" || ext == ".pts"; }


Tensor to_points(const std::vector<double>& v) {
  Tensor t = Tensor::empty(Shape{static_cast<int64_t>(v.size() / 3), 3});
  std::transform(v.begin(), v.end(), t.data<float>(), [](double x) { return static_cast<float>(x); });
  return t;
}

PointCloud from_pcd(const detail::PcdCloud& p, const std::string& name) {
  if (p.xyz.empty())
    detail::fail(name, "has no point with finite coordinates (", p.skipped, " skipped, WIDTH ", p.width, " HEIGHT ",
                 p.height, ")");
  PointCloud c;
  c.source = name;
  c.xyz = to_points(p.xyz);
  if (!p.normals.empty()) c.normals = to_points(p.normals);
  if (!p.colors.empty()) c.colors = to_points(p.colors);
  if (p.skipped > 0)
    c.warnings.push_back(name + ": skipped " + std::to_string(p.skipped) + " of " + std::to_string(p.skipped + c.xyz.size(0)) +
                         " points with a NaN or infinite coordinate" +
                         (p.height > 1 ? " (an organized " + std::to_string(p.width) + " x " + std::to_string(p.height) + " cloud)" : ""));
  return c;
}

PointCloud from_mesh(TriangleSoup soup) {
  PointCloud c;
  c.source = soup.source;
  c.xyz = to_points(soup.vertices);
  c.mesh = std::move(soup);
  return c;
}

}  // namespace

bool is_point_cloud_file(const std::string& path) {
  return is_text_cloud(lower_extension(path)) || lower_extension(path) == ".pcd" || is_mesh_file(path);
}

PointCloud parse_point_cloud(std::string_view bytes, const std::string& name) {
  const std::string ext = lower_extension(name);
  if (ext == ".ply") {
    std::vector<double> normals;
    PolygonSoup soup = detail::parse_ply(bytes, name, &normals);
    soup.source = name;
    if (soup.num_faces() > 0) return from_mesh(triangulate(std::move(soup), PolygonPolicy::FanTriangulate));
    if (soup.num_vertices() == 0) detail::fail(name, "has no points (the vertex element is empty)");
    PointCloud c;
    c.source = name;
    c.xyz = to_points(soup.vertices);
    if (!normals.empty()) c.normals = to_points(normals);
    return c;
  }
  if (ext == ".pcd") return from_pcd(detail::parse_pcd(bytes, name), name);
  if (is_text_cloud(ext)) {
    const detail::TextCloud t = detail::parse_xyz(bytes, name);
    PointCloud c;
    c.source = name;
    c.xyz = to_points(t.xyz);
    if (!t.normals.empty()) c.normals = to_points(t.normals);
    return c;
  }
  if (is_mesh_file(name)) return from_mesh(triangulate(parse_polygons(bytes, name), PolygonPolicy::FanTriangulate));
  detail::fail(name, "unknown point-cloud format '", ext, "' (expected .ply, .pcd, .xyz, .txt, .pts, .obj, .off or .stl)");
}

PointCloud read_point_cloud(const std::string& path) { return parse_point_cloud(detail::read_file_bytes(path), path); }

void validate_point_cloud(const Tensor& xyz, int64_t min_points, const std::string& source) {
  GEOGRAD_CHECK_AS(IoError, xyz.defined() && xyz.dim() == 2 && xyz.size(1) == 3 && xyz.dtype() == DType::F32, source,
                   ": point coordinates must be (N, 3) float32, got ",
                   xyz.defined() ? xyz.shape().str() + " " + dtype_name(xyz.dtype()) : "undefined");
  const int64_t n = xyz.size(0);
  GEOGRAD_CHECK_AS(IoError, n > 0, source, ": the point cloud is empty");
  GEOGRAD_CHECK_AS(IoError, n >= min_points, source, ": ", n, " points, fewer than the ", min_points,
                   " the model needs");
  const float* p = xyz.data<float>();
  bool all_same = true;
  for (int64_t i = 0; i < n; ++i) {
    for (int d = 0; d < 3; ++d) {
      GEOGRAD_CHECK_AS(IoError, std::isfinite(p[3 * i + d]), source, ": point ", i,
                       " has a NaN or infinite coordinate");
      all_same = all_same && p[3 * i + d] == p[d];
    }
  }
  GEOGRAD_CHECK_AS(IoError, !all_same, source, ": all ", n, " points of ", source, " coincide");
}

}  // namespace geograd::io
