#pragma once
// The shared body of the libFuzzer harnesses: a reader may refuse an input with
// an IoError, anything else (a crash, a sanitizer report, another exception, a
// hang) is a finding.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>

#include "geograd/core/error.h"
#include "geograd/io/mesh_io.h"
#include "geograd/io/point_io.h"

namespace geograd::fuzz {

inline std::string_view as_text(const uint8_t* data, size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

template <class F>
void refusals_allowed(F&& f) {
  try {
    f();
  } catch (const IoError&) {
  }
}

// A mesh reader (`name`'s extension picks it) and what callers do with its output.
inline void read_mesh(std::string_view bytes, const std::string& name) {
  refusals_allowed([&] {
    io::PolygonSoup soup = io::parse_polygons(bytes, name);
    io::mesh_stats(soup);
    io::triangulate(std::move(soup), io::PolygonPolicy::FanTriangulate);
  });
}

inline void read_point_cloud(std::string_view bytes, const std::string& name) {
  refusals_allowed([&] {
    const io::PointCloud cloud = io::parse_point_cloud(bytes, name);
    io::validate_point_cloud(cloud.xyz, 1, name);
  });
}

}  // namespace geograd::fuzz
