// MeshCNN's label files: every input read both as hard labels (.eseg) and as
// soft labels (.seseg).
#include "fuzz_readers.h"
#include "geograd/io/labels.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes = geograd::fuzz::as_text(data, size);
  geograd::fuzz::refusals_allowed([&] { geograd::io::parse_eseg(bytes, "fuzz.eseg", 1, 8); });
  geograd::fuzz::refusals_allowed([&] {
    int64_t columns = 0;
    geograd::io::parse_seseg(bytes, "fuzz.seseg", columns);
  });
  return 0;
}
