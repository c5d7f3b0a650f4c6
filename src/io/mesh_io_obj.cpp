// Wavefront OBJ: `v x y z [...]` and `f i[/t[/n]] ...` lines; everything else
// (vt, vn, g, o, s, usemtl, comments, ...) is skipped, as MeshCNN's loader does.
#include <climits>
#include <vector>

#include "mesh_io_detail.h"

namespace geograd::io::detail {

namespace {

// Vertex ids are int32.
constexpr const char* kIndexLimit = " (indices above 2147483648 are not supported)";

// A run of decimal digits with an optional sign: an index, even when too large for int64.
bool is_integer(std::string_view t) {
  if (!t.empty() && (t.front() == '+' || t.front() == '-')) t.remove_prefix(1);
  return !t.empty() && t.find_first_not_of("0123456789") == std::string_view::npos;
}

}  // namespace

PolygonSoup parse_obj(std::string_view bytes, const std::string& path) {
  PolygonSoup s;
  s.face_offsets.push_back(0);
  std::vector<int64_t> face_line;  // line of each face, for messages about forward indices
  LineReader lines(bytes);
  auto where = [&] { return concat("line ", lines.number(), ": "); };
  auto hint = [&] { return lines.at_unterminated_end() ? " (the file looks truncated)" : ""; };
  std::string_view line, tok;
  while (lines.next(line)) {
    if (!next_token(line, tok)) continue;
    if (tok == "v") {
      double xyz[3];
      int n = 0;
      for (; n < 3 && next_token(line, tok); ++n) {
        if (!parse_double(tok, xyz[n])) fail(path, where(), "'", tok, "' is not a number", hint());
      }
      if (n < 3) fail(path, where(), "vertex has ", n, " coordinates, needs 3", hint());
      if (!finite3(xyz)) fail(path, where(), "vertex ", s.num_vertices(), " has a NaN or infinite coordinate");
      s.vertices.insert(s.vertices.end(), xyz, xyz + 3);
    } else if (tok == "f") {
      int64_t corners = 0;
      while (next_token(line, tok)) {
        const std::string_view digits = tok.substr(0, tok.find('/'));
        int64_t i = 0;
        if (!parse_int(digits, i)) {
          if (is_integer(digits)) fail(path, where(), "vertex index ", digits, " is out of range", kIndexLimit);
          fail(path, where(), "'", tok, "' is not a vertex index", hint());
        }
        if (i == 0) fail(path, where(), "vertex index 0 is invalid (OBJ counts from 1)");
        const int64_t v = i > 0 ? i - 1 : s.num_vertices() + i;
        if (v < 0) fail(path, where(), "vertex index ", i, " points before the first vertex");
        if (v > INT32_MAX) fail(path, where(), "vertex index ", i, " is out of range", kIndexLimit);
        s.face_indices.push_back(static_cast<int32_t>(v));
        ++corners;
      }
      if (corners < 3) fail(path, where(), "face has ", corners, " corners, needs at least 3", hint());
      s.face_offsets.push_back(static_cast<int64_t>(s.face_indices.size()));
      face_line.push_back(lines.number());
    }
  }
  // Positive indices may refer to vertices defined later; check them now.
  for (int64_t f = 0; f < s.num_faces(); ++f) {
    for (int64_t c = s.face_offsets[f]; c < s.face_offsets[f + 1]; ++c) {
      if (s.face_indices[c] >= s.num_vertices()) {
        fail(path, "line ", face_line[f], ": vertex index ", int64_t{s.face_indices[c]} + 1,
             " is out of range (the file has ", s.num_vertices(), " vertices)");
      }
    }
  }
  return s;
}

}  // namespace geograd::io::detail
