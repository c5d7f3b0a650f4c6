#pragma once
// Internal to the point-cloud reader (point_io.cpp, point_io_xyz.cpp).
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

}  // namespace geograd::io::detail
