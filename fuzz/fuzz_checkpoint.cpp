// Checkpoint metadata (io::read_checkpoint_info: the safetensors header and the
// JSON inside __metadata__). That reader takes a path only, so each input goes
// through one scratch file.
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "fuzz_readers.h"
#include "geograd/io/checkpoint.h"

namespace {

struct ScratchFile {
  std::string path = (std::filesystem::temp_directory_path() /
                      ("geograd_fuzz_checkpoint_" + std::to_string(getpid()) + ".safetensors"))
                         .string();
  ~ScratchFile() { std::filesystem::remove(path); }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const ScratchFile file;
  std::ofstream(file.path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  geograd::fuzz::refusals_allowed([&] { geograd::io::read_checkpoint_info(file.path); });
  return 0;
}
