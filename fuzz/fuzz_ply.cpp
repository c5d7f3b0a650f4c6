// PLY (ascii and binary) as a mesh and as a point cloud (which also reads normals).
#include "fuzz_readers.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes = geograd::fuzz::as_text(data, size);
  geograd::fuzz::read_mesh(bytes, "fuzz.ply");
  geograd::fuzz::read_point_cloud(bytes, "fuzz.ply");
  return 0;
}
