// XYZ / TXT / PTS point clouds: one point per line, 3 or 6 numbers separated by
// whitespace and/or commas; blank lines and '#' comment lines skipped.
#include <cmath>

#include "mesh_io_detail.h"
#include "point_io_detail.h"

namespace geograd::io::detail {

namespace {

// Next number of a row whose separators are whitespace and commas.
bool next_field(std::string_view& s, std::string_view& field) {
  size_t i = 0;
  auto sep = [](char c) { return c == ',' || c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; };
  while (i < s.size() && sep(s[i])) ++i;
  if (i == s.size()) return false;
  size_t j = i;
  while (j < s.size() && !sep(s[j])) ++j;
  field = s.substr(i, j - i);
  s.remove_prefix(j);
  return true;
}

}  // namespace

TextCloud parse_xyz(std::string_view bytes, const std::string& path) {
  TextCloud out;
  LineReader lines(bytes);
  std::string_view line, field;
  int columns = 0;
  int64_t first_line = 0;
  double v[6];
  while (lines.next(line)) {
    std::string_view rest = line;
    int n = 0;
    while (next_field(rest, field)) {
      if (field.front() == '#' && n == 0) break;
      if (n == 6) fail(path, "line ", lines.number(), ": more than 6 values (expected x y z or x y z nx ny nz)");
      if (!parse_double(field, v[n])) {
        fail(path, "line ", lines.number(), ": '", field, "' is not a number",
             lines.at_unterminated_end() ? " (is the file truncated?)" : "");
      }
      ++n;
    }
    if (n == 0) continue;
    if (columns == 0) {
      if (n != 3 && n != 6) {
        fail(path, "line ", lines.number(), ": ", n, " values; expected 3 (x y z) or 6 (x y z nx ny nz)");
      }
      columns = n, first_line = lines.number();
    } else if (n != columns) {
      fail(path, "line ", lines.number(), ": ", n, " values, but line ", first_line, " has ", columns,
           lines.at_unterminated_end() ? " (is the file truncated?)" : "");
    }
    for (int c = 0; c < n; ++c)
      if (!std::isfinite(v[c])) fail(path, "line ", lines.number(), ": NaN or infinite value '", v[c], "'");
    out.xyz.insert(out.xyz.end(), v, v + 3);
    if (n == 6) out.normals.insert(out.normals.end(), v + 3, v + 6);
  }
  if (out.xyz.empty()) fail(path, "has no points (only blank or comment lines)");
  return out;
}

}  // namespace geograd::io::detail
