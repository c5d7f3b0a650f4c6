// STL meshes through io::parse_polygons.
#include "fuzz_readers.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  geograd::fuzz::read_mesh(geograd::fuzz::as_text(data, size), "fuzz.stl");
  return 0;
}
