// Reading and writing MeshCNN's .eseg and .seseg label files (labels.h).
#include "geograd/io/labels.h"

#include <cmath>
#include <cstdio>
#include <limits>

#include "geograd/io/atomic_file.h"
#include "mesh_io_detail.h"

namespace geograd::io {

using detail::fail;

std::vector<int64_t> parse_label_values(std::string_view bytes, const std::string& name) {
  detail::LineReader lines(bytes);
  std::string_view line, tok;
  std::vector<int64_t> out;
  while (lines.next(line)) {
    while (detail::next_token(line, tok)) {
      double v = 0;
      if (!detail::parse_double(tok, v) || v != std::floor(v) || std::fabs(v) > 2e9) {
        fail(name, "line ", lines.number(), ": '", tok, "' is not a whole-number label");
      }
      out.push_back(static_cast<int64_t>(v));
    }
  }
  return out;
}

std::vector<int32_t> parse_eseg(std::string_view bytes, const std::string& name, int32_t offset,
                                int64_t num_classes) {
  std::vector<int32_t> out;
  for (int64_t v : parse_label_values(bytes, name)) {
    const int64_t label = v - offset;
    if (label < 0 || label >= num_classes) {
      fail(name, "edge ", out.size(), ": label ", v, " is outside the ", num_classes, " classes starting at ", offset);
    }
    out.push_back(static_cast<int32_t>(label));
  }
  return out;
}

std::vector<float> parse_seseg(std::string_view bytes, const std::string& name, int64_t& columns) {
  detail::LineReader lines(bytes);
  std::string_view line, tok;
  std::vector<float> out;
  columns = -1;
  while (lines.next(line)) {
    int64_t n = 0;
    while (detail::next_token(line, tok)) {
      double v = 0;
      if (!detail::parse_double(tok, v) || !(std::fabs(v) <= std::numeric_limits<float>::max())) {
        fail(name, "line ", lines.number(), ": '", tok, "' is not a float32 number");
      }
      out.push_back(static_cast<float>(v));
      ++n;
    }
    if (n == 0) continue;
    if (columns < 0) columns = n;
    if (n != columns) fail(name, "line ", lines.number(), ": ", n, " values, earlier lines have ", columns);
  }
  if (columns < 0) fail(name, "has no labels");
  return out;
}

std::vector<int64_t> read_label_values(const std::string& path) {
  return parse_label_values(detail::read_file_bytes(path), path);
}

std::vector<int32_t> read_eseg(const std::string& path, int32_t offset, int64_t num_classes) {
  return parse_eseg(detail::read_file_bytes(path), path, offset, num_classes);
}

std::vector<float> read_seseg(const std::string& path, int64_t& columns) {
  return parse_seseg(detail::read_file_bytes(path), path, columns);
}

void write_eseg(std::ostream& out, const std::vector<int32_t>& labels, const std::vector<std::string>& label_names) {
  for (size_t e = 0; e < labels.size(); ++e) {
    GEOGRAD_CHECK_AS(IoError, labels[e] >= 0 && static_cast<size_t>(labels[e]) < label_names.size(), "edge ", e,
                     ": label ", labels[e], " has no name (", label_names.size(), " classes)");
    out << label_names[labels[e]] << '\n';
  }
}

void write_eseg(const std::string& path, const std::vector<int32_t>& labels,
                const std::vector<std::string>& label_names) {
  write_atomically(path, [&](std::ostream& out) { write_eseg(out, labels, label_names); });
}

void write_seseg(const std::string& path, const std::vector<float>& fractions, int64_t columns) {
  if (columns <= 0 || fractions.size() % static_cast<size_t>(columns) != 0) {
    fail(path, fractions.size(), " fractions do not make rows of ", columns, " columns");
  }
  std::string lines;
  char number[32];
  for (size_t i = 0; i < fractions.size(); ++i) {
    std::snprintf(number, sizeof number, "%f", static_cast<double>(fractions[i]));
    lines += number;
    lines += (i + 1) % static_cast<size_t>(columns) == 0 ? '\n' : ' ';
  }
  write_file_atomically(path, lines);
}

}  // namespace geograd::io
