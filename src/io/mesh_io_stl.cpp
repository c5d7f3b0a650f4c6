// STL, ascii or binary. A file is binary when its size is exactly 84 + 50 n for
// the facet count n in bytes 80..83 (binary files may also begin with "solid",
// so the text prefix alone cannot decide). STL stores three corners per facet;
// equal coordinates (bitwise, with -0 == +0) become one vertex, numbered by
// first appearance, so facets keep their file order.
#include <cstring>
#include <unordered_map>

#include "mesh_io_detail.h"

namespace geograd::io::detail {

namespace {

struct Key {
  uint64_t bits[3];
  bool operator==(const Key& o) const { return std::memcmp(bits, o.bits, sizeof bits) == 0; }
};
struct KeyHash {
  size_t operator()(const Key& k) const {
    uint64_t h = k.bits[0] * 0x9E3779B97F4A7C15ull;
    h ^= k.bits[1] + 0x7F4A7C159E3779B9ull + (h << 6) + (h >> 2);
    h ^= k.bits[2] + 0x94D049BB133111EBull + (h << 6) + (h >> 2);
    return static_cast<size_t>(h);
  }
};

class VertexWelder {
 public:
  explicit VertexWelder(PolygonSoup& s) : s_(s) {}
  int32_t add(const double* p) {
    Key k;
    for (int i = 0; i < 3; ++i) {
      const double v = p[i] == 0.0 ? 0.0 : p[i];  // -0 and +0 weld
      std::memcpy(&k.bits[i], &v, sizeof v);
    }
    auto [it, inserted] = ids_.try_emplace(k, static_cast<int32_t>(s_.num_vertices()));
    if (inserted) s_.vertices.insert(s_.vertices.end(), p, p + 3);
    return it->second;
  }

 private:
  PolygonSoup& s_;
  std::unordered_map<Key, int32_t, KeyHash> ids_;
};

void add_facet(PolygonSoup& s, VertexWelder& welder, const double* corners, int64_t facet, const std::string& path) {
  for (int c = 0; c < 3; ++c) {
    if (!finite3(corners + 3 * c)) fail(path, "facet ", facet, " has a NaN or infinite coordinate");
  }
  for (int c = 0; c < 3; ++c) s.face_indices.push_back(welder.add(corners + 3 * c));
  s.face_offsets.push_back(static_cast<int64_t>(s.face_indices.size()));
}

PolygonSoup parse_binary(std::string_view bytes, uint32_t n, const std::string& path) {
  PolygonSoup s;
  s.face_offsets.push_back(0);
  VertexWelder welder(s);
  for (uint32_t f = 0; f < n; ++f) {
    const char* rec = bytes.data() + 84 + 50 * static_cast<size_t>(f) + 12;  // skip the normal
    float xyz[9];
    std::memcpy(xyz, rec, sizeof xyz);
    double corners[9];
    for (int i = 0; i < 9; ++i) corners[i] = xyz[i];
    add_facet(s, welder, corners, f, path);
  }
  return s;
}

PolygonSoup parse_ascii(std::string_view bytes, const std::string& path) {
  PolygonSoup s;
  s.face_offsets.push_back(0);
  VertexWelder welder(s);
  LineReader lines(bytes);
  std::string_view line, tok;
  double corners[9];
  int pending = 0;  // corners read in the current facet
  bool ended = false;
  while (lines.next(line)) {
    if (!next_token(line, tok)) continue;
    if (tok == "vertex") {
      if (pending == 3) fail(path, "line ", lines.number(), ": facet with more than 3 vertices");
      for (int k = 0; k < 3; ++k) {
        if (!next_token(line, tok) || !parse_double(tok, corners[3 * pending + k])) {
          fail(path, "line ", lines.number(), ": vertex needs 3 numbers",
               lines.at_unterminated_end() ? " (the file looks truncated)" : "");
        }
      }
      ++pending;
    } else if (tok == "endloop") {
      if (pending != 3) fail(path, "line ", lines.number(), ": facet has ", pending, " vertices, needs 3");
      add_facet(s, welder, corners, s.num_faces(), path);
      pending = 0;
    } else if (tok == "endsolid") {
      ended = true;
    }
  }
  if (pending != 0) fail(path, "is truncated: the file ends inside facet ", s.num_faces());
  if (!ended && s.num_faces() > 0 && lines.at_unterminated_end()) {
    fail(path, "is truncated: no endsolid line after facet ", s.num_faces() - 1);
  }
  return s;
}

}  // namespace

PolygonSoup parse_stl(std::string_view bytes, const std::string& path) {
  if (bytes.size() >= 84) {
    uint32_t n = 0;
    std::memcpy(&n, bytes.data() + 80, 4);
    if (bytes.size() == 84 + 50 * static_cast<uint64_t>(n)) return parse_binary(bytes, n, path);
  }
  if (without_bom(bytes).substr(0, 5) == "solid") return parse_ascii(bytes, path);
  if (bytes.size() >= 84) {
    uint32_t n = 0;
    std::memcpy(&n, bytes.data() + 80, 4);
    fail(path, "is truncated or not STL: binary STL with ", n, " facets needs ", 84 + 50 * static_cast<uint64_t>(n),
         " bytes, the file has ", bytes.size());
  }
  fail(path, "is not an STL file (too short for binary, no 'solid' for ascii)");
}

}  // namespace geograd::io::detail
