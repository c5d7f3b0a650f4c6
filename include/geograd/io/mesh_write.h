#pragma once
// Writing meshes a person can open: binary-free ASCII PLY with per-face colours
// (MeshLab, Blender and ParaView read `red green blue` uchar face properties),
// written atomically.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace geograd::io {

using Rgb = std::array<uint8_t, 3>;

// A fixed palette of distinguishable colours; label i gets palette[i % size].
Rgb label_color(int64_t label);
std::string color_hex(const Rgb& c);  // "#rrggbb"

// vertices: V x 3; faces: F x 3; face_colors: F colours. Throws IoError.
void write_colored_ply(const std::string& path, const std::vector<double>& vertices, const std::vector<int32_t>& faces,
                       const std::vector<Rgb>& face_colors);

}  // namespace geograd::io
