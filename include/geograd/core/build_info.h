#pragma once
// What this build of geograd is: its version and the versions of the libraries it
// was compiled against, read from their own version macros (for `geograd
// --version` and checkpoint metadata).
#include <string>
#include <utility>
#include <vector>

namespace geograd {

// The project version, e.g. "0.1.0".
std::string geograd_version();

// (component, version) pairs in a fixed order: geograd, Eigen, OpenMesh, CGAL,
// FLANN, compiler, OpenMP, SIMD. A library whose headers were absent at build
// time reports "not available".
std::vector<std::pair<std::string, std::string>> build_info();

}  // namespace geograd
