#pragma once
// Writing files so that a reader never sees half of one: write to a temporary
// file beside the target, flush, then rename over it. On failure the temporary
// is removed and geograd::IoError names the path.
#include <functional>
#include <ostream>
#include <string>

namespace geograd::io {

// Calls write(stream) on a temporary file, then renames it to `path`.
void write_atomically(const std::string& path, const std::function<void(std::ostream&)>& write);
void write_file_atomically(const std::string& path, const std::string& contents);

}  // namespace geograd::io
