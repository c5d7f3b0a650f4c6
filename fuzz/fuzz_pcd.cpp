// PCD point clouds in their three encodings (ascii, binary, binary_compressed: LZF).
#include "fuzz_readers.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  geograd::fuzz::read_point_cloud(geograd::fuzz::as_text(data, size), "fuzz.pcd");
  return 0;
}
