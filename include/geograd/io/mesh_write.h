#pragma once
// Writing meshes a person can open: binary-free ASCII PLY with per-face colours
// (MeshLab, Blender and ParaView read `red green blue` uchar face properties)
// and plain OBJ,
// written atomically (io/atomic_file.h) when given a path.
#include <array>
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

namespace geograd::io {

using Rgb = std::array<uint8_t, 3>;

// A fixed palette of distinguishable colours; label i gets palette[i % size].
Rgb label_color(int64_t label);
std::string color_hex(const Rgb& c);  // "#rrggbb"

// vertices: V x 3; faces: F x 3; face_colors: F colours, or none (a PLY without
// colour properties). Throws IoError.
void write_colored_ply(std::ostream& out, const std::vector<double>& vertices, const std::vector<int32_t>& faces,
                       const std::vector<Rgb>& face_colors);
void write_colored_ply(const std::string& path, const std::vector<double>& vertices, const std::vector<int32_t>& faces,
                       const std::vector<Rgb>& face_colors);

// A labelled point cloud: vertices only, each with `red green blue` uchar and an
// int `label`. points: N x 3; labels: N (colour label_color(label)). Throws IoError.
void write_labelled_points_ply(std::ostream& out, const std::vector<double>& points,
                               const std::vector<int32_t>& labels);
void write_labelled_points_ply(const std::string& path, const std::vector<double>& points,
                               const std::vector<int32_t>& labels);

// A plain Wavefront OBJ: `v x y z` lines, then `f a b c` (1-based). vertices:
// V x 3; faces: F x 3. Throws IoError.
void write_obj(std::ostream& out, const std::vector<double>& vertices, const std::vector<int32_t>& faces);
void write_obj(const std::string& path, const std::vector<double>& vertices, const std::vector<int32_t>& faces);

}  // namespace geograd::io
