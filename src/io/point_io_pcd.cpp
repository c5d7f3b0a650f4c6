// PCD v0.7 (the Point Cloud Library's format) in its three encodings: a text header
// (FIELDS, SIZE, TYPE, COUNT, WIDTH, HEIGHT, VIEWPOINT, POINTS, DATA), then
//   ascii              one point per line, every field's COUNT values
//   binary             the points one after another, each its fields in order
//                      (little endian)
//   binary_compressed  two uint32 (compressed and uncompressed size), then LZF
//                      (liblzf) of the same values field by field: all points' x,
//                      then all y, ...
// x y z are required; normal_x normal_y normal_z and rgb / rgba (PCL packs 8-bit
// r g b into the low three bytes of a 4-byte value, float or unsigned) are read
// when present; every other field is skipped. Points with a NaN or infinite
// coordinate (an organized cloud's missing returns) are skipped and counted.
#include <lzf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "mesh_io_detail.h"
#include "point_io_detail.h"

namespace geograd::io::detail {

namespace {

// LZF turns at most 3 bytes into a back-reference of 264: a larger claimed
// uncompressed size cannot be true, and is not allocated.
constexpr double kMaxLzfRatio = 88.0;

struct Field {
  std::string name;
  int size = 4;       // bytes per value
  char type = 'F';    // F (float), I (signed), U (unsigned)
  int count = 1;      // values
  int64_t offset = 0; // bytes into a binary point
};

struct Header {
  std::vector<Field> fields;
  int64_t width = -1, height = 1, points = -1;
  std::string data;
  int64_t point_bytes = 0;
  int64_t lines = 0;      // header lines, for ascii line numbers
  size_t body = 0;        // byte offset of the data
};

int64_t parse_count(const std::string& path, int64_t line, std::string_view key, std::string_view token) {
  double v = 0;
  if (!parse_double(token, v) || v < 0 || v != std::floor(v) || v > 1e12)
    fail(path, line > 0 ? "line " + std::to_string(line) + ": " : "PCD header: ", key, " '", token, "' is not a count");
  return static_cast<int64_t>(v);
}

Header parse_header(std::string_view bytes, const std::string& path) {
  Header h;
  LineReader lines(bytes);
  std::string_view line;
  std::vector<std::string_view> sizes, types, counts;
  while (h.data.empty()) {
    if (!lines.next(line)) fail(path, "the PCD header ends before its DATA line (is the file truncated?)");
    std::string_view rest = line, key, token;
    if (!next_token(rest, key) || key.front() == '#') continue;
    std::vector<std::string_view> values;
    while (next_token(rest, token)) values.push_back(token);
    const int64_t n = lines.number();
    if (key == "VERSION") continue;
    if (key == "FIELDS" || key == "COLUMNS") {
      for (std::string_view v : values) h.fields.push_back({std::string(v)});
    } else if (key == "SIZE") {
      sizes = values;
    } else if (key == "TYPE") {
      types = values;
    } else if (key == "COUNT") {
      counts = values;
    } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
      if (values.size() != 1) fail(path, "line ", n, ": ", key, " takes one count");
      (key == "WIDTH" ? h.width : key == "HEIGHT" ? h.height : h.points) = parse_count(path, n, key, values[0]);
    } else if (key == "VIEWPOINT") {
      continue;  // the sensor pose; the points are already in the cloud's frame
    } else if (key == "DATA") {
      if (values.size() != 1 || (values[0] != "ascii" && values[0] != "binary" && values[0] != "binary_compressed"))
        fail(path, "line ", n, ": DATA must be ascii, binary or binary_compressed");
      h.data = std::string(values[0]);
    } else {
      fail(path, "line ", n, ": unknown PCD header line '", key, "'");
    }
  }
  h.lines = lines.number();
  h.body = static_cast<size_t>(lines.position() - bytes.data());
  if (h.fields.empty()) fail(path, "the PCD header has no FIELDS");
  const size_t nf = h.fields.size();
  if (sizes.size() != nf || types.size() != nf || (!counts.empty() && counts.size() != nf))
    fail(path, "PCD header: ", nf, " FIELDS but ", sizes.size(), " SIZE, ", types.size(), " TYPE and ", counts.size(),
         " COUNT values");
  for (size_t f = 0; f < nf; ++f) {
    Field& field = h.fields[f];
    field.size = static_cast<int>(parse_count(path, 0, "SIZE", sizes[f]));
    field.count = counts.empty() ? 1 : static_cast<int>(parse_count(path, 0, "COUNT", counts[f]));
    if (types[f].size() != 1 || std::string_view("FIU").find(types[f][0]) == std::string_view::npos)
      fail(path, "PCD header: TYPE '", types[f], "' of field ", field.name, " (expected F, I or U)");
    field.type = types[f][0];
    const bool ok = field.type == 'F' ? field.size == 4 || field.size == 8
                                      : field.size == 1 || field.size == 2 || field.size == 4 || field.size == 8;
    if (!ok || field.count < 1 || field.count > 1 << 20)
      fail(path, "PCD header: field ", field.name, " has SIZE ", field.size, " TYPE ", field.type, " COUNT ",
           field.count);
    field.offset = h.point_bytes;
    h.point_bytes += static_cast<int64_t>(field.size) * field.count;
    if (h.point_bytes > 1 << 24) fail(path, "PCD header: a point of more than 16 MB (", h.fields.size(), " fields)");
  }
  if (h.width < 0) fail(path, "the PCD header has no WIDTH");
  if (h.points < 0) h.points = h.width * h.height;
  if (h.points != h.width * h.height)
    fail(path, "PCD header: POINTS ", h.points, " is not WIDTH x HEIGHT = ", h.width, " x ", h.height);
  return h;
}

// One value of a field, as a double; 4-byte colours come back as their bits.
double read_value(const char* p, const Field& f) {
  auto get = [&](auto zero) {
    decltype(zero) v;
    std::memcpy(&v, p, sizeof v);
    return static_cast<double>(v);
  };
  switch (f.type) {
    case 'F': return f.size == 4 ? get(float{}) : get(double{});
    case 'I': return f.size == 1 ? get(int8_t{}) : f.size == 2 ? get(int16_t{}) : f.size == 4 ? get(int32_t{}) : get(int64_t{});
    default: return f.size == 1 ? get(uint8_t{}) : f.size == 2 ? get(uint16_t{}) : f.size == 4 ? get(uint32_t{}) : get(uint64_t{});
  }
}

// PCL's packed colour: the value's 4 bytes (whatever TYPE says) as 0x??RRGGBB.
void unpack_rgb(const char* p, double* rgb) {
  uint32_t bits;
  std::memcpy(&bits, p, 4);
  rgb[0] = ((bits >> 16) & 255) / 255.0, rgb[1] = ((bits >> 8) & 255) / 255.0, rgb[2] = (bits & 255) / 255.0;
}

int find(const Header& h, const char* name) {
  for (size_t f = 0; f < h.fields.size(); ++f)
    if (h.fields[f].name == name) return static_cast<int>(f);
  return -1;
}

// The fields the reader keeps, by index into the header's fields (-1: absent).
struct Layout {
  int xyz[3], normal[3], rgb;
};

Layout layout(const Header& h, const std::string& path) {
  Layout l{};
  const char* names[] = {"x", "y", "z", "normal_x", "normal_y", "normal_z"};
  for (int k = 0; k < 3; ++k) l.xyz[k] = find(h, names[k]), l.normal[k] = find(h, names[3 + k]);
  l.rgb = find(h, "rgb") >= 0 ? find(h, "rgb") : find(h, "rgba");
  for (int k = 0; k < 3; ++k)
    if (l.xyz[k] < 0) fail(path, "PCD header: no field ", names[k], " (FIELDS must include x y z)");
  if ((l.normal[0] >= 0) != (l.normal[1] >= 0) || (l.normal[0] >= 0) != (l.normal[2] >= 0))
    fail(path, "PCD header: some of normal_x normal_y normal_z but not all three");
  if (l.rgb >= 0 && h.fields[l.rgb].size != 4) fail(path, "PCD header: rgb must have SIZE 4 (PCL's packed colour)");
  return l;
}

// Adds point i if its coordinates are finite; `at(field, i)` points at field's
// first value for point i.
template <class At>
void add_point(const Header& h, const Layout& l, int64_t i, At at, PcdCloud& out) {
  double x[3], n[3], c[3];
  for (int k = 0; k < 3; ++k) x[k] = read_value(at(l.xyz[k], i), h.fields[l.xyz[k]]);
  if (!std::isfinite(x[0]) || !std::isfinite(x[1]) || !std::isfinite(x[2])) {
    ++out.skipped;
    return;
  }
  out.xyz.insert(out.xyz.end(), x, x + 3);
  if (l.normal[0] >= 0) {
    for (int k = 0; k < 3; ++k) n[k] = read_value(at(l.normal[k], i), h.fields[l.normal[k]]);
    out.normals.insert(out.normals.end(), n, n + 3);
  }
  if (l.rgb >= 0) {
    unpack_rgb(at(l.rgb, i), c);
    out.colors.insert(out.colors.end(), c, c + 3);
  }
}

void parse_ascii(std::string_view bytes, const std::string& path, const Header& h, const Layout& l, PcdCloud& out) {
  LineReader lines(bytes.substr(h.body));
  std::string_view line, token;
  int64_t values_per_point = 0;
  for (const Field& f : h.fields) values_per_point += f.count;
  std::vector<char> point(static_cast<size_t>(h.point_bytes));
  int64_t i = 0;
  while (i < h.points && lines.next(line)) {
    const int64_t n = h.lines + lines.number();
    std::string_view rest = line;
    int64_t got = 0;
    for (const Field& f : h.fields)
      for (int c = 0; c < f.count; ++c) {
        if (!next_token(rest, token))
          fail(path, "line ", n, ": ", got, " values, the fields need ", values_per_point,
               lines.at_unterminated_end() ? " (is the file truncated?)" : "");
        double v = 0;
        // A packed colour is written as the float whose bits it is, or as the integer.
        if (!parse_double(token, v)) fail(path, "line ", n, ": '", token, "' is not a number");
        char* p = point.data() + f.offset + static_cast<int64_t>(c) * f.size;
        if (f.type == 'F' && f.size == 4) {
          const float x = static_cast<float>(v);
          std::memcpy(p, &x, 4);
        } else if (f.type == 'F') {
          std::memcpy(p, &v, 8);
        } else {
          if (!std::isfinite(v) || v != std::floor(v))
            fail(path, "line ", n, ": '", token, "' is not an integer (field ", f.name, " has TYPE ", f.type, ")");
          // Its bits must fit the field: a signed field takes negative values, and
          // either kind any value its SIZE holds as unsigned (a packed colour).
          const double span = std::ldexp(1.0, 8 * f.size);
          if (!(v >= (f.type == 'I' ? -span / 2 : 0) && v < span))
            fail(path, "line ", n, ": ", token, " does not fit field ", f.name, " (TYPE ", f.type, " SIZE ", f.size, ")");
          const uint64_t bits = v < 0 ? static_cast<uint64_t>(static_cast<int64_t>(v)) : static_cast<uint64_t>(v);
          std::memcpy(p, &bits, static_cast<size_t>(f.size));  // little endian: the low bytes
        }
        ++got;
      }
    if (next_token(rest, token)) fail(path, "line ", n, ": more than the ", values_per_point, " values the fields need");
    add_point(h, l, 0, [&](int f, int64_t) { return point.data() + h.fields[f].offset; }, out);
    ++i;
  }
  if (i < h.points) fail(path, "has ", i, " of its ", h.points, " points (is the file truncated?)");
}

}  // namespace

PcdCloud parse_pcd(std::string_view bytes, const std::string& path) {
  const Header h = parse_header(bytes, path);
  const Layout l = layout(h, path);
  PcdCloud out;
  out.width = h.width, out.height = h.height;
  if (h.data == "ascii") {
    parse_ascii(bytes, path, h, l, out);
    return out;
  }
  const std::string_view body = bytes.substr(h.body);
  const int64_t expected = h.points * h.point_bytes;
  if (h.data == "binary") {
    if (static_cast<int64_t>(body.size()) < expected)
      fail(path, "binary PCD data is ", body.size(), " bytes; ", h.points, " points of ", h.point_bytes,
           " bytes need ", expected, " (is the file truncated?)");
    for (int64_t i = 0; i < h.points; ++i)
      add_point(h, l, i, [&](int f, int64_t p) { return body.data() + p * h.point_bytes + h.fields[f].offset; }, out);
    return out;
  }
  uint32_t sizes[2];
  if (body.size() < sizeof sizes) fail(path, "binary_compressed PCD data has no size words (is the file truncated?)");
  std::memcpy(sizes, body.data(), sizeof sizes);
  const uint32_t compressed = sizes[0], uncompressed = sizes[1];
  if (uncompressed != expected)
    fail(path, "binary_compressed PCD says ", uncompressed, " bytes uncompressed; ", h.points, " points of ",
         h.point_bytes, " bytes are ", expected);
  if (body.size() - sizeof sizes < compressed)
    fail(path, "binary_compressed PCD data is ", body.size() - sizeof sizes, " bytes of the ", compressed,
         " it says (is the file truncated?)");
  if (uncompressed > kMaxLzfRatio * compressed + 64)
    fail(path, "binary_compressed PCD claims ", uncompressed, " bytes from ", compressed, ", more than LZF can give");
  std::vector<char> raw(uncompressed);
  if (uncompressed > 0 &&
      lzf_decompress(body.data() + sizeof sizes, compressed, raw.data(), uncompressed) != uncompressed)
    fail(path, "binary_compressed PCD data does not decompress to its ", uncompressed, " bytes (corrupt LZF)");
  // Field by field: field f's values for all points start at points x its offset.
  for (int64_t i = 0; i < h.points; ++i)
    add_point(h, l, i, [&](int f, int64_t p) {
      const Field& field = h.fields[f];
      return raw.data() + h.points * field.offset + p * field.size * field.count;
    }, out);
  return out;
}

}  // namespace geograd::io::detail
