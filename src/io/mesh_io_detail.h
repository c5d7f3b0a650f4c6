#pragma once
// Shared pieces of the mesh readers (src/io/mesh_io_*.cpp): whole-file reads,
// whitespace tokens, locale-free number parsing, and error helpers that put the
// file name in front of every message.
#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "geograd/core/error.h"
#include "geograd/io/mesh_io.h"

namespace geograd::io::detail {

using ::geograd::detail::concat;

template <class... Args>
[[noreturn]] void fail(const std::string& path, const Args&... args) {
  throw IoError(concat(path, ": ", args...));
}

// The whole file as bytes; missing, unreadable, empty and non-regular files
// (directories, FIFOs, devices: a read could block forever) are errors here.
std::string read_file_bytes(const std::string& path);

// `text` without a leading UTF-8 byte-order mark (some Windows editors write one).
inline std::string_view without_bom(std::string_view text) {
  return text.substr(0, 3) == "\xEF\xBB\xBF" ? text.substr(3) : text;
}

// Walks a text buffer line by line (after any byte-order mark); `number` is
// 1-based for messages.
class LineReader {
 public:
  explicit LineReader(std::string_view text)
      : p_(without_bom(text).data()), end_(text.data() + text.size()),
        newline_at_end_(!text.empty() && text.back() == '\n') {}
  bool next(std::string_view& line) {
    if (p_ >= end_) return false;
    const char* start = p_;
    while (p_ < end_ && *p_ != '\n') ++p_;
    line = std::string_view(start, static_cast<size_t>(p_ - start));
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (p_ < end_) ++p_;
    ++number_;
    return true;
  }
  int64_t number() const { return number_; }
  const char* position() const { return p_; }  // start of the next line
  // True when the line just returned is the last one and no newline follows it:
  // a cut-off file usually ends like that, so messages add a "truncated?" hint.
  bool at_unterminated_end() const { return p_ >= end_ && !newline_at_end_; }

 private:
  const char* p_;
  const char* end_;
  bool newline_at_end_;
  int64_t number_ = 0;
};

// Next whitespace-separated token of `s` (advancing it); false at the end.
inline bool next_token(std::string_view& s, std::string_view& token) {
  size_t i = 0;
  while (i < s.size() && (s[i] == ' ' || s[i] == '\t' || s[i] == '\r' || s[i] == '\f' || s[i] == '\v')) ++i;
  if (i == s.size()) {
    s = {};
    return false;
  }
  size_t j = i;
  while (j < s.size() && !(s[j] == ' ' || s[j] == '\t' || s[j] == '\r' || s[j] == '\f' || s[j] == '\v')) ++j;
  token = s.substr(i, j - i);
  s.remove_prefix(j);
  return true;
}

// Whole-token numbers (no trailing garbage). NaN and inf parse; callers check
// finiteness so they can say which vertex is bad.
inline bool parse_double(std::string_view t, double& out) {
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  const auto r = std::from_chars(t.data(), t.data() + t.size(), out);
  return r.ec == std::errc() && r.ptr == t.data() + t.size() && !t.empty();
}
inline bool parse_int(std::string_view t, int64_t& out) {
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  const auto r = std::from_chars(t.data(), t.data() + t.size(), out);
  return r.ec == std::errc() && r.ptr == t.data() + t.size() && !t.empty();
}

inline bool finite3(const double* p) { return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]); }

// Per-format parsers: bytes in, polygons out, with indices already 0-based and
// range-checked and coordinates finite.
PolygonSoup parse_obj(std::string_view bytes, const std::string& path);
PolygonSoup parse_off(std::string_view bytes, const std::string& path);
// `normals`: if given and the vertex element has nx, ny, nz, filled with V x 3
// finite values (left empty otherwise).
PolygonSoup parse_ply(std::string_view bytes, const std::string& path, std::vector<double>* normals = nullptr);
PolygonSoup parse_stl(std::string_view bytes, const std::string& path);

}  // namespace geograd::io::detail
