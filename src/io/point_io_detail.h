#pragma once
// Internal to the point-cloud reader (point_io.cpp, point_io_xyz.cpp, point_io_pcd.cpp).
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace geograd::io::detail {

// A parsed text cloud: xyz N x 3, normals N x 3 or empty.
struct TextCloud {
  std::vector<double> xyz, normals;
};

// "x y z [nx ny nz]" rows separated by whitespace and/or commas.
TextCloud parse_xyz(std::string_view bytes, const std::string& path);

// A parsed PCD cloud (point_io_pcd.cpp): the points with finite coordinates,
// xyz N x 3, normals and colours (in [0, 1]) N x 3 or empty; how many were
// skipped; the header's WIDTH and HEIGHT (HEIGHT > 1: an organized cloud).
struct PcdCloud {
  std::vector<double> xyz, normals, colors;
  int64_t skipped = 0;
  int64_t width = 0, height = 0;
};

PcdCloud parse_pcd(std::string_view bytes, const std::string& path);

}  // namespace geograd::io::detail
