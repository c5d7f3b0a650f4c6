#pragma once
// Safetensors files (the Hugging Face format, readable by PyTorch and NumPy):
//   8 bytes   little-endian u64 N, the header length
//   N bytes   UTF-8 JSON object {"name": {"dtype": "F32", "shape": [..],
//             "data_offsets": [begin, end]}, ..., "__metadata__": {"k": "v"}}
//   the rest  tensor bytes, offsets relative to the end of the header
// geograd reads and writes F32, F64, I32 and I64; any other dtype is refused with
// an IoError naming the tensor. Every structural rule of the format is checked on
// read (see read_safetensors_header), so a truncated or hand-edited file fails
// with a message naming the file and the problem instead of loading garbage.
#include <cstdint>
#include <map>
#include <string>
#include <string_view>

#include "geograd/tensor/tensor.h"

namespace geograd::io {

struct TensorFile {
  std::map<std::string, Tensor> tensors;
  std::map<std::string, std::string> metadata;  // "__metadata__": string -> string
};

// Where one tensor's bytes sit in the data section.
struct TensorEntry {
  DType dtype = DType::F32;
  Shape shape;
  uint64_t begin = 0, end = 0;
};

struct SafetensorsHeader {
  std::map<std::string, TensorEntry> tensors;
  std::map<std::string, std::string> metadata;
  uint64_t data_start = 0;  // file offset of the data section (8 + N)
};

// Largest header accepted, as in the reference implementation.
inline constexpr uint64_t kMaxSafetensorsHeader = 100'000'000;

// Parses and validates the header only (cheap: reads 8 + N bytes). Throws IoError.
SafetensorsHeader read_safetensors_header(const std::string& path);
// Reads the whole file. Throws IoError.
TensorFile read_safetensors(const std::string& path);
// read_safetensors on a whole file's bytes in memory; `name` stands for the file.
TensorFile parse_safetensors(std::string_view bytes, const std::string& name);
// Writes atomically through io::write_atomically (temp file beside the target,
// then rename). Tensors are laid out as the reference writer does (by dtype, widest
// first, then by name), so every tensor is naturally aligned and the output is
// byte-for-byte deterministic; the header is padded with spaces to 8 bytes.
void write_safetensors(const std::string& path, const TensorFile& file);

// "F32", "F64", "I32", "I64".
const char* safetensors_dtype_name(DType dtype);

}  // namespace geograd::io
