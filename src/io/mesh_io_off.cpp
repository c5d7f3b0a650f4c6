// OFF: a header `[ST][C][N]OFF`, the counts `V F [E]` (on the header line or the
// next), then V vertex lines `x y z [extra]` and F face lines `k i1 .. ik
// [colour]`, 0-based. `#` starts a comment.
#include <climits>

#include "mesh_io_detail.h"

namespace geograd::io::detail {

namespace {

// Next line with something on it, comments removed.
bool next_content_line(LineReader& lines, std::string_view& line) {
  while (lines.next(line)) {
    const size_t hash = line.find('#');
    if (hash != std::string_view::npos) line = line.substr(0, hash);
    if (line.find_first_not_of(" \t\r\f\v") != std::string_view::npos) return true;
  }
  return false;
}

bool is_off_keyword(std::string_view t) {
  if (t.size() >= 2 && t.substr(0, 2) == "ST") t.remove_prefix(2);
  if (!t.empty() && t.front() == 'C') t.remove_prefix(1);
  if (!t.empty() && t.front() == 'N') t.remove_prefix(1);
  return t == "OFF";
}

}  // namespace

PolygonSoup parse_off(std::string_view bytes, const std::string& path) {
  LineReader lines(bytes);
  std::string_view line, tok;
  if (!next_content_line(lines, line) || !next_token(line, tok)) fail(path, "has no OFF header");
  if (!is_off_keyword(tok)) {
    fail(path, "line ", lines.number(), ": expected an OFF header, found '", tok,
         "' (4OFF, nOFF and other variants are not supported)");
  }
  std::string_view counts = line, probe = line;
  const bool counts_on_header_line = next_token(probe, tok);
  if (counts_on_header_line && tok == "BINARY") fail(path, "binary OFF is not supported");
  if (!counts_on_header_line && !next_content_line(lines, counts)) fail(path, "ends before the vertex/face counts");
  int64_t nv = 0, nf = 0;
  if (!next_token(counts, tok) || !parse_int(tok, nv) || !next_token(counts, tok) || !parse_int(tok, nf) || nv < 0 ||
      nf < 0 || nv > INT32_MAX || nf > INT32_MAX) {
    fail(path, "line ", lines.number(), ": expected the counts 'vertices faces [edges]'");
  }

  // Each vertex and face needs a line of its own: a larger count is a damaged header.
  if (nv + nf > static_cast<int64_t>(bytes.size())) {
    fail(path, "is truncated or damaged: the header declares ", nv, " vertices and ", nf, " faces in a file of ",
         bytes.size(), " bytes");
  }
  PolygonSoup s;
  s.vertices.reserve(3 * static_cast<size_t>(nv));
  for (int64_t v = 0; v < nv; ++v) {
    if (!next_content_line(lines, line)) {
      fail(path, "is truncated: the header declares ", nv, " vertices, the file ends after ", v);
    }
    double xyz[3];
    for (int k = 0; k < 3; ++k) {
      if (!next_token(line, tok) || !parse_double(tok, xyz[k])) {
        fail(path, "line ", lines.number(), ": vertex ", v, " needs 3 numbers",
             lines.at_unterminated_end() ? " (the file looks truncated)" : "");
      }
    }
    if (!finite3(xyz)) fail(path, "line ", lines.number(), ": vertex ", v, " has a NaN or infinite coordinate");
    s.vertices.insert(s.vertices.end(), xyz, xyz + 3);
  }
  s.face_offsets.reserve(static_cast<size_t>(nf) + 1);
  s.face_offsets.push_back(0);
  for (int64_t f = 0; f < nf; ++f) {
    if (!next_content_line(lines, line)) {
      fail(path, "is truncated: the header declares ", nf, " faces, the file ends after ", f);
    }
    int64_t k = 0;
    if (!next_token(line, tok) || !parse_int(tok, k) || k < 0) {
      fail(path, "line ", lines.number(), ": face ", f, " must start with its corner count");
    }
    if (k < 3) fail(path, "line ", lines.number(), ": face ", f, " has ", k, " corners, needs at least 3");
    for (int64_t c = 0; c < k; ++c) {
      int64_t i = 0;
      if (!next_token(line, tok) || !parse_int(tok, i)) {
        fail(path, "line ", lines.number(), ": face ", f, " declares ", k, " corners but lists ", c,
             lines.at_unterminated_end() ? " (the file looks truncated)" : "");
      }
      if (i < 0 || i >= nv) {
        fail(path, "line ", lines.number(), ": vertex index ", i, " is out of range (", nv, " vertices)");
      }
      s.face_indices.push_back(static_cast<int32_t>(i));
    }
    s.face_offsets.push_back(static_cast<int64_t>(s.face_indices.size()));
  }
  if (next_content_line(lines, line)) {
    fail(path, "line ", lines.number(), ": the header declares ", nv, " vertices and ", nf,
         " faces but the file holds more");
  }
  return s;
}

}  // namespace geograd::io::detail
