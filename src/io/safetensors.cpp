#include "geograd/io/safetensors.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>
#include <set>
#include <vector>

#include "geograd/io/atomic_file.h"

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__,
              "safetensors data is little-endian; this reader copies bytes as they are");

#define SAFETENSORS_CHECK(cond, path, ...) \
  GEOGRAD_CHECK_AS(::geograd::IoError, cond, path, ": ", __VA_ARGS__)

namespace geograd::io {
namespace {

using json = nlohmann::json;

// --- dtypes -----------------------------------------------------------------

const char* const kSupported = "geograd reads F32, F64, I32 and I64 only";

bool parse_dtype(const std::string& s, DType* out) {
  for (DType t : {DType::F32, DType::F64, DType::I32, DType::I64}) {
    if (s == safetensors_dtype_name(t)) {
      *out = t;
      return true;
    }
  }
  return false;
}

// The reference writer orders tensors by its dtype enum, descending
// (I64 > F64 > F32 > I32), then by name.
int layout_rank(DType t) {
  switch (t) {
    case DType::I64: return 0;
    case DType::F64: return 1;
    case DType::F32: return 2;
    case DType::I32: return 3;
  }
  return 4;
}

// --- files ------------------------------------------------------------------

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

FilePtr open_for_reading(const std::string& path, uint64_t* size) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  SAFETENSORS_CHECK(std::filesystem::exists(status), path, "no such file");
  SAFETENSORS_CHECK(std::filesystem::is_regular_file(status), path, "not a regular file");
  FilePtr f(std::fopen(path.c_str(), "rb"));
  SAFETENSORS_CHECK(f != nullptr, path, "cannot open: ", std::strerror(errno));
  *size = std::filesystem::file_size(path, ec);
  SAFETENSORS_CHECK(!ec, path, "cannot read the file size: ", ec.message());
  return f;
}

void read_exactly(std::FILE* f, uint64_t offset, void* dst, uint64_t n, const std::string& path) {
  if (n == 0) return;
  SAFETENSORS_CHECK(fseeko(f, static_cast<off_t>(offset), SEEK_SET) == 0 &&
                        std::fread(dst, 1, n, f) == n,
                    path, "read of ", n, " bytes at offset ", offset, " failed (file changed or truncated?)");
}

// --- header parsing -----------------------------------------------------------

// nlohmann keeps the last of repeated keys silently; the format forbids them.
json parse_json_rejecting_duplicates(std::string_view text, const std::string& path) {
  std::vector<std::set<std::string>> keys;  // one set per open object
  std::string top_key;
  auto callback = [&](int depth, json::parse_event_t ev, json& parsed) {
    if (ev == json::parse_event_t::object_start) keys.emplace_back();
    if (ev == json::parse_event_t::object_end) keys.pop_back();
    if (ev == json::parse_event_t::key) {
      const std::string k = parsed.get<std::string>();
      if (depth == 1) top_key = k;
      SAFETENSORS_CHECK(keys.back().insert(k).second, path,
                        depth == 1 ? "duplicate tensor name '" + k + "' in header"
                                   : "duplicate key '" + k + "' inside header entry '" + top_key + "'");
    }
    return true;
  };
  try {
    return json::parse(text, callback);
  } catch (const json::exception& e) {
    throw IoError(path + ": header is not valid UTF-8 JSON (" + e.what() + ")");
  }
}

std::map<std::string, std::string> parse_metadata(const json& j, const std::string& path) {
  SAFETENSORS_CHECK(j.is_object(), path, "__metadata__ must be a JSON object of strings");
  std::map<std::string, std::string> out;
  for (const auto& [k, v] : j.items()) {
    SAFETENSORS_CHECK(v.is_string(), path, "__metadata__ value for key '", k, "' is not a string");
    out[k] = v.get<std::string>();
  }
  return out;
}

uint64_t checked_mul(uint64_t a, uint64_t b, const std::string& path, const std::string& name) {
  uint64_t r;
  SAFETENSORS_CHECK(!__builtin_mul_overflow(a, b, &r), path, "tensor '", name, "': shape is too large");
  return r;
}

TensorEntry parse_entry(const std::string& name, const json& j, const std::string& path) {
  SAFETENSORS_CHECK(j.is_object(), path, "tensor '", name, "': entry must be a JSON object");
  for (const char* field : {"dtype", "shape", "data_offsets"})
    SAFETENSORS_CHECK(j.contains(field), path, "tensor '", name, "': missing \"", field, "\"");
  TensorEntry e;
  const json& dt = j.at("dtype");
  SAFETENSORS_CHECK(dt.is_string(), path, "tensor '", name, "': dtype must be a string");
  SAFETENSORS_CHECK(parse_dtype(dt.get<std::string>(), &e.dtype), path, "tensor '", name,
                    "' has unsupported dtype ", dt.get<std::string>(), "; ", kSupported);

  const json& shape = j.at("shape");
  SAFETENSORS_CHECK(shape.is_array(), path, "tensor '", name, "': shape must be an array");
  SAFETENSORS_CHECK(shape.size() <= static_cast<size_t>(Shape::kMaxRank), path, "tensor '", name,
                    "' has rank ", shape.size(), "; geograd supports at most ", Shape::kMaxRank);
  uint64_t numel = 1;
  for (const json& d : shape) {
    SAFETENSORS_CHECK(d.is_number_unsigned(), path, "tensor '", name, "': shape ", shape.dump(),
                      " must hold non-negative integers");
    numel = checked_mul(numel, d.get<uint64_t>(), path, name);
    SAFETENSORS_CHECK(numel <= static_cast<uint64_t>(INT64_MAX), path, "tensor '", name, "': shape is too large");
    e.shape.push_back(static_cast<int64_t>(d.get<uint64_t>()));
  }

  const json& off = j.at("data_offsets");
  SAFETENSORS_CHECK(off.is_array() && off.size() == 2 && off[0].is_number_unsigned() &&
                        off[1].is_number_unsigned(),
                    path, "tensor '", name, "': data_offsets must be [begin, end] (non-negative integers)");
  e.begin = off[0].get<uint64_t>();
  e.end = off[1].get<uint64_t>();
  SAFETENSORS_CHECK(e.begin <= e.end, path, "tensor '", name, "': data_offsets [", e.begin, ", ", e.end,
                    "] end before they begin");
  const uint64_t need = checked_mul(numel, dtype_size(e.dtype), path, name);
  SAFETENSORS_CHECK(e.end - e.begin == need, path, "tensor '", name, "': data_offsets span ", e.end - e.begin,
                    " bytes but ", safetensors_dtype_name(e.dtype), " ", e.shape.str(), " needs ", need);
  return e;
}

// Offsets must tile [0, data_len) exactly: no gap, no overlap, nothing left over.
void check_layout(const std::map<std::string, TensorEntry>& tensors, uint64_t data_len,
                  const std::string& path) {
  std::vector<std::pair<const std::string*, const TensorEntry*>> order;
  for (const auto& [name, e] : tensors) order.emplace_back(&name, &e);
  std::sort(order.begin(), order.end(), [](const auto& a, const auto& b) {
    return std::tie(a.second->begin, a.second->end) < std::tie(b.second->begin, b.second->end);
  });
  uint64_t pos = 0;
  std::string prev = "the start of the data section";
  for (const auto& [name, e] : order) {
    SAFETENSORS_CHECK(e->begin >= pos, path, "tensor '", *name, "' (bytes ", e->begin, "..", e->end,
                      ") overlaps ", prev, " (ends at byte ", pos, ")");
    SAFETENSORS_CHECK(e->begin == pos, path, "gap in the data section: tensor '", *name, "' begins at byte ",
                      e->begin, " but ", prev, " ends at byte ", pos);
    pos = e->end;
    prev = "tensor '" + *name + "'";
  }
  SAFETENSORS_CHECK(pos <= data_len, path, "truncated: the tensors need ", pos, " bytes of data but only ",
                    data_len, " follow the header");
  SAFETENSORS_CHECK(pos == data_len, path, "the data section has ", data_len - pos,
                    " trailing bytes that no tensor covers");
}

// N from the first 8 bytes of a file of `size` bytes, checked against that size.
uint64_t header_length(std::string_view first_bytes, uint64_t size, const std::string& path) {
  SAFETENSORS_CHECK(size > 0, path, "empty file (0 bytes); not a safetensors file");
  SAFETENSORS_CHECK(size >= 8 && first_bytes.size() >= 8, path, "truncated: ", size,
                    " bytes, too short for the 8-byte header length");
  uint64_t n = 0;
  for (int i = 7; i >= 0; --i) n = (n << 8) | static_cast<unsigned char>(first_bytes[i]);
  SAFETENSORS_CHECK(n <= kMaxSafetensorsHeader, path, "header length ", n, " exceeds the limit of ",
                    kMaxSafetensorsHeader, " bytes; not a safetensors file?");
  SAFETENSORS_CHECK(n <= size - 8, path, "truncated: the header length is ", n, " bytes but only ", size - 8,
                    " bytes follow it");
  return n;
}

// `text`: the N header bytes of a file of `size` bytes.
SafetensorsHeader parse_header(std::string_view text, uint64_t size, const std::string& path) {
  SAFETENSORS_CHECK(!text.empty() && text[0] == '{', path, "header does not start with '{'; not a safetensors file?");
  const json j = parse_json_rejecting_duplicates(text, path);
  SAFETENSORS_CHECK(j.is_object(), path, "header is not a JSON object");

  SafetensorsHeader h;
  h.data_start = 8 + text.size();
  for (const auto& [name, v] : j.items()) {
    if (name == "__metadata__")
      h.metadata = parse_metadata(v, path);
    else
      h.tensors.emplace(name, parse_entry(name, v, path));
  }
  check_layout(h.tensors, size - h.data_start, path);
  return h;
}

SafetensorsHeader read_header(std::FILE* f, uint64_t size, const std::string& path) {
  char len_bytes[8] = {};
  if (size >= 8) read_exactly(f, 0, len_bytes, 8, path);
  std::string text(header_length(std::string_view(len_bytes, 8), size, path), '\0');
  read_exactly(f, 8, text.data(), text.size(), path);
  return parse_header(text, size, path);
}

// The tensors of a checked header; copy(file_offset, destination, bytes) fetches their data.
template <class CopyBytes>
TensorFile load_tensors(SafetensorsHeader h, CopyBytes copy) {
  TensorFile out;
  out.metadata = std::move(h.metadata);
  for (const auto& [name, e] : h.tensors) {
    Tensor t = Tensor::empty(e.shape, e.dtype);
    copy(h.data_start + e.begin, t.raw_data(), e.end - e.begin);
    out.tensors.emplace(name, std::move(t));
  }
  return out;
}

// --- writing ----------------------------------------------------------------

struct Placed {
  const std::string* name;
  const Tensor* tensor;
};

std::vector<Placed> layout_order(const TensorFile& file, const std::string& path) {
  std::vector<Placed> order;
  for (const auto& [name, t] : file.tensors) {
    SAFETENSORS_CHECK(name != "__metadata__", path, "'__metadata__' is reserved and cannot name a tensor");
    SAFETENSORS_CHECK(t.defined(), path, "tensor '", name, "' is undefined (an empty handle)");
    order.push_back({&name, &t});
  }
  std::stable_sort(order.begin(), order.end(), [](const Placed& a, const Placed& b) {
    return layout_rank(a.tensor->dtype()) < layout_rank(b.tensor->dtype());
  });
  return order;
}

std::string build_header(const TensorFile& file, const std::vector<Placed>& order, const std::string& path) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  if (!file.metadata.empty()) {
    auto& meta = j["__metadata__"] = nlohmann::ordered_json::object();
    for (const auto& [k, v] : file.metadata) meta[k] = v;
  }
  uint64_t pos = 0;
  for (const Placed& p : order) {
    auto& e = j[*p.name];
    e["dtype"] = safetensors_dtype_name(p.tensor->dtype());
    e["shape"] = p.tensor->shape().vec();
    e["data_offsets"] = {pos, pos + p.tensor->nbytes()};
    pos += p.tensor->nbytes();
  }
  std::string text;
  try {
    text = j.dump();
  } catch (const nlohmann::ordered_json::exception& e) {
    throw IoError(path + ": a tensor name or metadata string is not valid UTF-8 (" + e.what() + ")");
  }
  text.append((8 - text.size() % 8) % 8, ' ');
  return text;
}

void write_contents(std::ostream& out, const std::string& header, const std::vector<Placed>& order) {
  char len_bytes[8];
  for (int i = 0; i < 8; ++i) len_bytes[i] = static_cast<char>(uint64_t{header.size()} >> (8 * i));
  out.write(len_bytes, 8);
  out.write(header.data(), static_cast<std::streamsize>(header.size()));
  for (const Placed& p : order)
    out.write(static_cast<const char*>(p.tensor->raw_data()), static_cast<std::streamsize>(p.tensor->nbytes()));
}

}  // namespace

const char* safetensors_dtype_name(DType dtype) {
  switch (dtype) {
    case DType::F32: return "F32";
    case DType::F64: return "F64";
    case DType::I32: return "I32";
    case DType::I64: return "I64";
  }
  return "?";
}

SafetensorsHeader read_safetensors_header(const std::string& path) {
  uint64_t size = 0;
  FilePtr f = open_for_reading(path, &size);
  return read_header(f.get(), size, path);
}

TensorFile read_safetensors(const std::string& path) {
  uint64_t size = 0;
  FilePtr f = open_for_reading(path, &size);
  return load_tensors(read_header(f.get(), size, path), [&](uint64_t offset, void* dst, uint64_t n) {
    read_exactly(f.get(), offset, dst, n, path);
  });
}

TensorFile parse_safetensors(std::string_view bytes, const std::string& name) {
  const uint64_t n = header_length(bytes, bytes.size(), name);
  SafetensorsHeader h = parse_header(bytes.substr(8, n), bytes.size(), name);
  return load_tensors(std::move(h), [&](uint64_t offset, void* dst, uint64_t count) {
    if (count > 0) std::memcpy(dst, bytes.data() + offset, count);
  });
}

void write_safetensors(const std::string& path, const TensorFile& file) {
  const std::vector<Placed> order = layout_order(file, path);
  const std::string header = build_header(file, order, path);
  SAFETENSORS_CHECK(header.size() <= kMaxSafetensorsHeader, path, "header of ", header.size(),
                    " bytes exceeds the format's limit of ", kMaxSafetensorsHeader);
  write_atomically(path, [&](std::ostream& out) { write_contents(out, header, order); });
}

}  // namespace geograd::io
