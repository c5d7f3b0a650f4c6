#include "geograd/io/atomic_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "geograd/core/error.h"

namespace geograd::io {

void write_atomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  try {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    GEOGRAD_CHECK_AS(IoError, out.good(), path, ": cannot open for writing (", std::strerror(errno), ")");
    write(out);
    out.flush();
    GEOGRAD_CHECK_AS(IoError, out.good(), path, ": write failed (", std::strerror(errno), ")");
    out.close();
    GEOGRAD_CHECK_AS(IoError, std::rename(tmp.c_str(), path.c_str()) == 0, path, ": cannot rename the temporary file (",
                     std::strerror(errno), ")");
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
}

void write_file_atomically(const std::string& path, const std::string& contents) {
  write_atomically(path, [&](std::ostream& out) { out.write(contents.data(), static_cast<std::streamsize>(contents.size())); });
}

}  // namespace geograd::io
