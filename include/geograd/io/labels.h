#pragma once
// MeshCNN's per-edge label files, one line per edge in MeshCNN's edge order:
//   .eseg   one hard label per line, as a whole number (the segmentation sets
//           number their classes from 1; readers subtract the dataset's offset);
//   .seseg  one row of per-class fractions per line (soft labels).
// Errors are geograd::IoError naming the file (and the line or edge).
#include <cstdint>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace geograd::io {

// Every whole number of a label file as written, one or more per line (.eseg
// files and a dataset's classes.txt).
std::vector<int64_t> read_label_values(const std::string& path);
// Hard labels minus `offset`; each must land in [0, num_classes).
std::vector<int32_t> read_eseg(const std::string& path, int32_t offset, int64_t num_classes);
// Soft labels as stored: E rows of `columns` fractions (E x columns, row-major).
std::vector<float> read_seseg(const std::string& path, int64_t& columns);
// The same from a file's bytes; `name` goes in the messages.
std::vector<int64_t> parse_label_values(std::string_view bytes, const std::string& name);
std::vector<int32_t> parse_eseg(std::string_view bytes, const std::string& name, int32_t offset, int64_t num_classes);
std::vector<float> parse_seseg(std::string_view bytes, const std::string& name, int64_t& columns);

// One line per edge: label_names[label] (the values as the training data wrote
// them); to a path, atomically (io/atomic_file.h).
void write_eseg(std::ostream& out, const std::vector<int32_t>& labels, const std::vector<std::string>& label_names);
void write_eseg(const std::string& path, const std::vector<int32_t>& labels, const std::vector<std::string>& label_names);
// fractions: E x columns, one row per line with six decimals as MeshCNN writes them.
void write_seseg(const std::string& path, const std::vector<float>& fractions, int64_t columns);

}  // namespace geograd::io
