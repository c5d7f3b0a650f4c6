// Text point clouds (.xyz, .txt, .pts: one parser).
#include "fuzz_readers.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  geograd::fuzz::read_point_cloud(geograd::fuzz::as_text(data, size), "fuzz.xyz");
  return 0;
}
