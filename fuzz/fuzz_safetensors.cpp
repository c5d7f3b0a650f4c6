// Safetensors files, header and tensor data, through io::parse_safetensors.
#include "fuzz_readers.h"
#include "geograd/io/safetensors.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  geograd::fuzz::refusals_allowed(
      [&] { geograd::io::parse_safetensors(geograd::fuzz::as_text(data, size), "fuzz.safetensors"); });
  return 0;
}
