#include "geograd/io/mesh_write.h"

#include <cstdio>
#include <ostream>

#include "geograd/core/error.h"
#include "geograd/io/atomic_file.h"

namespace geograd::io {

namespace {
// Tableau-like palette: neighbouring labels differ strongly.
constexpr Rgb kPalette[] = {{31, 119, 180}, {255, 127, 14}, {44, 160, 44},   {214, 39, 40},  {148, 103, 189},
                            {140, 86, 75},  {227, 119, 194}, {127, 127, 127}, {188, 189, 34}, {23, 190, 207},
                            {174, 199, 232}, {255, 187, 120}};
// vertices V x 3, faces F x 3 with every index in range.
void check_triangles(const std::vector<double>& vertices, const std::vector<int32_t>& faces) {
  GEOGRAD_CHECK_AS(IoError, vertices.size() % 3 == 0 && faces.size() % 3 == 0, "a mesh of ", vertices.size(),
                   " vertex coordinates and ", faces.size(), " face indices is not V x 3 and F x 3");
  const size_t V = vertices.size() / 3;
  for (int32_t v : faces) GEOGRAD_CHECK_AS(IoError, v >= 0 && static_cast<size_t>(v) < V, "face index ", v, " out of range");
}

}  // namespace

Rgb label_color(int64_t label) {
  const int64_t n = sizeof(kPalette) / sizeof(kPalette[0]);
  return kPalette[((label % n) + n) % n];
}

std::string color_hex(const Rgb& c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c[0], c[1], c[2]);
  return buf;
}

void write_colored_ply(std::ostream& out, const std::vector<double>& vertices, const std::vector<int32_t>& faces,
                       const std::vector<Rgb>& face_colors) {
  const bool colored = !face_colors.empty();
  check_triangles(vertices, faces);
  GEOGRAD_CHECK_AS(IoError, !colored || face_colors.size() * 3 == faces.size(), faces.size() / 3, " faces but ",
                   face_colors.size(), " face colours");
  const size_t V = vertices.size() / 3, F = faces.size() / 3;
  out << "ply\nformat ascii 1.0\ncomment written by geograd\nelement vertex " << V
      << "\nproperty float x\nproperty float y\nproperty float z\nelement face " << F
      << "\nproperty list uchar int vertex_indices\n"
      << (colored ? "property uchar red\nproperty uchar green\nproperty uchar blue\n" : "") << "end_header\n";
  char buf[96];
  for (size_t i = 0; i < V; ++i) {
    std::snprintf(buf, sizeof buf, "%.9g %.9g %.9g\n", vertices[3 * i], vertices[3 * i + 1], vertices[3 * i + 2]);
    out << buf;
  }
  for (size_t f = 0; f < F; ++f) {
    if (colored) {
      const Rgb& c = face_colors[f];
      std::snprintf(buf, sizeof buf, "3 %d %d %d %u %u %u\n", faces[3 * f], faces[3 * f + 1], faces[3 * f + 2], c[0],
                    c[1], c[2]);
    } else {
      std::snprintf(buf, sizeof buf, "3 %d %d %d\n", faces[3 * f], faces[3 * f + 1], faces[3 * f + 2]);
    }
    out << buf;
  }
}

void write_colored_ply(const std::string& path, const std::vector<double>& vertices, const std::vector<int32_t>& faces,
                       const std::vector<Rgb>& face_colors) {
  write_atomically(path, [&](std::ostream& out) { write_colored_ply(out, vertices, faces, face_colors); });
}

void write_labelled_points_ply(std::ostream& out, const std::vector<double>& points,
                               const std::vector<int32_t>& labels) {
  GEOGRAD_CHECK_AS(IoError, points.size() == 3 * labels.size(), points.size() / 3, " points but ", labels.size(),
                   " labels");
  out << "ply\nformat ascii 1.0\ncomment written by geograd\nelement vertex " << labels.size()
      << "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nproperty uchar green\n"
         "property uchar blue\nproperty int label\nend_header\n";
  char buf[128];
  for (size_t i = 0; i < labels.size(); ++i) {
    const Rgb c = label_color(labels[i]);
    std::snprintf(buf, sizeof buf, "%.9g %.9g %.9g %u %u %u %d\n", points[3 * i], points[3 * i + 1],
                  points[3 * i + 2], c[0], c[1], c[2], labels[i]);
    out << buf;
  }
}

void write_labelled_points_ply(const std::string& path, const std::vector<double>& points,
                               const std::vector<int32_t>& labels) {
  write_atomically(path, [&](std::ostream& out) { write_labelled_points_ply(out, points, labels); });
}

void write_obj(std::ostream& out, const std::vector<double>& vertices, const std::vector<int32_t>& faces) {
  check_triangles(vertices, faces);
  out << "# written by geograd\n";
  char buf[96];
  for (size_t i = 0; i < vertices.size() / 3; ++i) {
    std::snprintf(buf, sizeof buf, "v %.17g %.17g %.17g\n", vertices[3 * i], vertices[3 * i + 1], vertices[3 * i + 2]);
    out << buf;
  }
  for (size_t f = 0; f < faces.size() / 3; ++f) {
    std::snprintf(buf, sizeof buf, "f %d %d %d\n", faces[3 * f] + 1, faces[3 * f + 1] + 1, faces[3 * f + 2] + 1);
    out << buf;
  }
}

void write_obj(const std::string& path, const std::vector<double>& vertices, const std::vector<int32_t>& faces) {
  write_atomically(path, [&](std::ostream& out) { write_obj(out, vertices, faces); });
}

}  // namespace geograd::io
