// PLY (ascii, binary_little_endian, binary_big_endian). Reads x/y/z of the
// `vertex` element and the `vertex_indices` (or `vertex_index`) list of the
// `face` element (and nx/ny/nz when the caller asks: point clouds); every other
// element and property is read past and dropped.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "mesh_io_detail.h"

namespace geograd::io::detail {

namespace {

enum class PlyType { I8, U8, I16, U16, I32, U32, F32, F64 };
enum class PlyFormat { Ascii, BinaryLittle, BinaryBig };

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::F32;        // the item type for lists
  bool is_list = false;
  PlyType count_type = PlyType::U8;   // lists only
};

struct PlyElement {
  std::string name;
  int64_t count = 0;
  std::vector<PlyProperty> properties;
};

bool parse_type(std::string_view t, PlyType& out) {
  struct Name { const char* a; const char* b; PlyType type; };
  static const Name names[] = {{"char", "int8", PlyType::I8},     {"uchar", "uint8", PlyType::U8},
                               {"short", "int16", PlyType::I16},  {"ushort", "uint16", PlyType::U16},
                               {"int", "int32", PlyType::I32},    {"uint", "uint32", PlyType::U32},
                               {"float", "float32", PlyType::F32}, {"double", "float64", PlyType::F64}};
  for (const Name& n : names) {
    if (t == n.a || t == n.b) {
      out = n.type;
      return true;
    }
  }
  return false;
}

size_t type_size(PlyType t) {
  switch (t) {
    case PlyType::I8: case PlyType::U8: return 1;
    case PlyType::I16: case PlyType::U16: return 2;
    case PlyType::I32: case PlyType::U32: case PlyType::F32: return 4;
    case PlyType::F64: return 8;
  }
  return 0;
}

// The data section as a stream of numbers, whatever its encoding.
class PlyReader {
 public:
  PlyReader(PlyFormat format, std::string_view data, const std::string& path)
      : format_(format), rest_(data), path_(path) {}

  // False when the data ends; a malformed ascii number is an error.
  bool read(PlyType type, double& out) {
    if (format_ == PlyFormat::Ascii) {
      const size_t i = rest_.find_first_not_of(kSpace);
      if (i == std::string_view::npos) return false;
      const size_t j = std::min(rest_.find_first_of(kSpace, i), rest_.size());
      const std::string_view tok = rest_.substr(i, j - i);
      rest_.remove_prefix(j);
      if (!parse_double(tok, out)) fail(path_, "'", tok, "' in the data section is not a number");
      return true;
    }
    const size_t n = type_size(type);
    if (rest_.size() < n) return false;
    // Assemble the value's bits in host order (the host is little-endian: x86-64, arm64).
    uint64_t raw = 0;
    for (size_t i = 0; i < n; ++i) {
      const size_t shift = 8 * (format_ == PlyFormat::BinaryBig ? n - 1 - i : i);
      raw |= static_cast<uint64_t>(static_cast<unsigned char>(rest_[i])) << shift;
    }
    rest_.remove_prefix(n);
    out = decode(type, raw);
    return true;
  }
  // Bytes left over; ascii whitespace does not count.
  size_t left() const {
    return format_ == PlyFormat::Ascii && rest_.find_first_not_of(kSpace) == std::string_view::npos ? 0 : rest_.size();
  }

 private:
  static constexpr const char* kSpace = " \t\r\n\f\v";

  static double decode(PlyType type, uint64_t raw) {
    auto as = [raw](auto v) {
      std::memcpy(&v, &raw, sizeof v);
      return static_cast<double>(v);
    };
    switch (type) {
      case PlyType::I8: return as(int8_t{});
      case PlyType::U8: return as(uint8_t{});
      case PlyType::I16: return as(int16_t{});
      case PlyType::U16: return as(uint16_t{});
      case PlyType::I32: return as(int32_t{});
      case PlyType::U32: return as(uint32_t{});
      case PlyType::F32: return as(float{});
      case PlyType::F64: return as(double{});
    }
    return 0;
  }

  PlyFormat format_;
  std::string_view rest_;
  const std::string& path_;
};

struct PlyHeader {
  PlyFormat format = PlyFormat::Ascii;
  std::vector<PlyElement> elements;
  size_t data_start = 0;
};

PlyHeader parse_header(std::string_view bytes, const std::string& path) {
  PlyHeader h;
  LineReader lines(bytes);
  std::string_view line, tok;
  if (!lines.next(line) || line != "ply") fail(path, "is not a PLY file (the first line must be 'ply')");
  bool have_format = false;
  while (true) {
    if (!lines.next(line)) fail(path, "is truncated: the header has no end_header line");
    const int64_t no = lines.number();
    std::string_view rest = line;
    if (!next_token(rest, tok) || tok == "comment" || tok == "obj_info") continue;
    if (tok == "end_header") break;
    if (tok == "format") {
      next_token(rest, tok);
      if (tok == "ascii") h.format = PlyFormat::Ascii;
      else if (tok == "binary_little_endian") h.format = PlyFormat::BinaryLittle;
      else if (tok == "binary_big_endian") h.format = PlyFormat::BinaryBig;
      else fail(path, "line ", no, ": unknown PLY format '", tok, "'");
      have_format = true;
    } else if (tok == "element") {
      PlyElement e;
      std::string_view count;
      if (!next_token(rest, tok) || !next_token(rest, count) || !parse_int(count, e.count) || e.count < 0) {
        fail(path, "line ", no, ": expected 'element <name> <count>'");
      }
      e.name = std::string(tok);
      h.elements.push_back(std::move(e));
    } else if (tok == "property") {
      if (h.elements.empty()) fail(path, "line ", no, ": property before any element");
      PlyProperty p;
      std::string_view t1, t2, name;
      bool ok = next_token(rest, t1);
      if (ok && t1 == "list") {
        p.is_list = true;
        ok = next_token(rest, t1) && parse_type(t1, p.count_type) && next_token(rest, t2) && parse_type(t2, p.type);
      } else {
        ok = ok && parse_type(t1, p.type);
      }
      if (!ok || !next_token(rest, name)) fail(path, "line ", no, ": malformed property '", line, "'");
      p.name = std::string(name);
      h.elements.back().properties.push_back(std::move(p));
    } else {
      fail(path, "line ", no, ": unknown header keyword '", tok, "'");
    }
  }
  if (!have_format) fail(path, "the PLY header has no format line");
  h.data_start = static_cast<size_t>(lines.position() - bytes.data());  // just past end_header's newline
  return h;
}

// Checked before any cast to an integer: list lengths and indices may come as
// floats, and casting NaN or a float beyond the integer's range is undefined.
bool whole_number_upto(double v, double max) { return v >= 0 && v <= max && v == std::floor(v); }

int find_property(const PlyElement& e, std::initializer_list<const char*> names) {
  for (size_t i = 0; i < e.properties.size(); ++i) {
    for (const char* n : names) {
      if (e.properties[i].name == n) return static_cast<int>(i);
    }
  }
  return -1;
}

}  // namespace

PolygonSoup parse_ply(std::string_view bytes, const std::string& path, std::vector<double>* normals) {
  const PlyHeader h = parse_header(bytes, path);
  // Every row takes at least one byte: a larger count is a damaged header (and
  // must not drive an allocation).
  const int64_t data_bytes = static_cast<int64_t>(bytes.size() - h.data_start);
  for (const PlyElement& e : h.elements) {
    if (e.count > data_bytes) {
      fail(path, "is truncated or damaged: element '", e.name, "' declares ", e.count, " rows, the data has ",
           data_bytes, " bytes");
    }
  }
  PlyReader data(h.format, std::string_view(bytes).substr(h.data_start), path);
  PolygonSoup s;
  s.face_offsets.push_back(0);
  bool have_vertex = false;
  for (const PlyElement& e : h.elements) {
    const bool is_vertex = e.name == "vertex", is_face = e.name == "face";
    int xyz[3] = {-1, -1, -1}, nxyz[3] = {-1, -1, -1}, corners = -1;
    if (is_vertex) {
      xyz[0] = find_property(e, {"x"}), xyz[1] = find_property(e, {"y"}), xyz[2] = find_property(e, {"z"});
      if (xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0) fail(path, "the vertex element lacks x, y or z");
      have_vertex = true;
      s.vertices.resize(3 * static_cast<size_t>(e.count));
      nxyz[0] = find_property(e, {"nx"}), nxyz[1] = find_property(e, {"ny"}), nxyz[2] = find_property(e, {"nz"});
      if (!normals || nxyz[0] < 0 || nxyz[1] < 0 || nxyz[2] < 0) nxyz[0] = nxyz[1] = nxyz[2] = -1;
      else normals->resize(3 * static_cast<size_t>(e.count));
    }
    if (is_face) {
      corners = find_property(e, {"vertex_indices", "vertex_index"});
      if (corners < 0 || !e.properties[corners].is_list) fail(path, "the face element has no vertex_indices list");
    }
    auto truncated = [&](int64_t row) {
      fail(path, "is truncated: the data ends in element '", e.name, "' row ", row, " of ", e.count);
    };
    for (int64_t row = 0; row < e.count; ++row) {
      for (size_t p = 0; p < e.properties.size(); ++p) {
        const PlyProperty& prop = e.properties[p];
        double value = 0;
        if (!prop.is_list) {
          if (!data.read(prop.type, value)) truncated(row);
          for (int k = 0; k < 3; ++k) {
            if (static_cast<int>(p) == xyz[k]) s.vertices[3 * row + k] = value;
            if (static_cast<int>(p) == nxyz[k]) (*normals)[3 * row + k] = value;
          }
          continue;
        }
        double count = 0;
        if (!data.read(prop.count_type, count)) truncated(row);
        if (!whole_number_upto(count, 4294967295.0)) {
          fail(path, "element '", e.name, "' row ", row, ": bad list length ", count);
        }
        const bool keep = static_cast<int>(p) == corners;
        if (keep && count < 3) fail(path, "face ", row, " has ", count, " corners, needs at least 3");
        for (int64_t c = 0; c < static_cast<int64_t>(count); ++c) {
          if (!data.read(prop.type, value)) truncated(row);
          if (keep) {
            if (!whole_number_upto(value, 2147483647.0)) {
              fail(path, "face ", row, ": '", value, "' is not a vertex index");
            }
            s.face_indices.push_back(static_cast<int32_t>(value));
          }
        }
        if (keep) s.face_offsets.push_back(static_cast<int64_t>(s.face_indices.size()));
      }
      if (is_vertex && !finite3(&s.vertices[3 * row])) fail(path, "vertex ", row, " has a NaN or infinite coordinate");
      if (is_vertex && nxyz[0] >= 0 && !finite3(&(*normals)[3 * row])) fail(path, "vertex ", row, " has a NaN or infinite normal");
    }
  }
  if (data.left() > 0) {
    std::string counts;
    for (const PlyElement& e : h.elements) counts += concat(counts.empty() ? "" : ", ", e.count, " ", e.name);
    fail(path, "the header declares ", counts, " rows but the file holds more: ", data.left(),
         " bytes after the last of them");
  }
  if (!have_vertex) fail(path, "has no vertex element");
  for (int64_t f = 0; f < s.num_faces(); ++f) {
    for (int64_t c = s.face_offsets[f]; c < s.face_offsets[f + 1]; ++c) {
      if (s.face_indices[c] >= s.num_vertices()) {
        fail(path, "face ", f, ": vertex index ", s.face_indices[c], " is out of range (", s.num_vertices(),
             " vertices)");
      }
    }
  }
  return s;
}

}  // namespace geograd::io::detail
