#pragma once
// Internal to recon: vertices no face uses removed from a V x 3 array, the
// faces renumbered (interior samples a triangulation left out, points a surface
// reconstruction did not take).
#include <cstdint>
#include <utility>
#include <vector>

namespace geograd::recon {

inline void drop_unused_vertices(std::vector<double>& vertices, std::vector<int32_t>& faces) {
  std::vector<int32_t> id(vertices.size() / 3, -1);
  for (int32_t v : faces) id[v] = 0;
  std::vector<double> kept;
  for (size_t v = 0; v < id.size(); ++v)
    if (id[v] == 0) {
      id[v] = static_cast<int32_t>(kept.size() / 3);
      kept.insert(kept.end(), vertices.begin() + 3 * v, vertices.begin() + 3 * v + 3);
    }
  for (int32_t& v : faces) v = id[v];
  vertices = std::move(kept);
}

}  // namespace geograd::recon
